// The sampler's flags, shared by every ddp subcommand that samples (plan, eval, bench, run).
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::cli {

struct SamplerFlags {
  sampling::SamplerOptions options;
  std::string strategy{sampling::toString(sampling::SamplerOptions{}.strategy)};  ///< the sampler's default
  double return_condition{NAN};
  double cost_weight_ee{NAN};  ///< unset: the strategy's default
  std::string device{"cpu"};
  int threads{1};

  /// Registers --strategy --horizon --samples --steps --eta --guidance-scale --return-condition
  /// --start-repeats --goal-repeats --cost-weight-ee --cost-weight-collision --collision-margin
  /// --seed --device --threads.
  void add(CLI::App& cmd, bool with_strategy = true);
  /// Resolves the strings into options (throws UsageError) and applies --threads.
  sampling::SamplerOptions resolve();
};

}  // namespace ompl_ddp::cli
