// The sampler's flags, shared by every ddp subcommand that samples (plan, eval, select, bench,
// report, run, experiment): one flag per entry of the option table (sampling/option_table.h),
// named, described and bounded there, plus --preset, --device and --threads.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>

#include "ompl_ddp/sampling/option_table.h"

namespace ompl_ddp::cli {

struct SamplerFlags {
  /// The defaults of the flags: a command's own preset. Set it before add().
  sampling::SamplerOptions options;
  std::string device{"cpu"};
  int threads{1};

  /// Registers the flag of every option (or of the options named in `only`; the strategy's
  /// only when `with_strategy`), --preset, --device and --threads.
  void add(CLI::App& cmd, bool with_strategy = true, const std::vector<std::string>& only = {});
  /// `options`, or the preset given by --preset over them (the preset's changes from the
  /// library's defaults replace `options`' fields; a field the preset leaves at the library's
  /// default keeps the command's, as ddp bench's margin), with every flag given on the command
  /// line applied; checked (sampling::validate) and --threads applied. Throws UsageError.
  sampling::SamplerOptions resolve();

private:
  struct Flag {
    const sampling::SamplerParameter* parameter{nullptr};
    CLI::Option* option{nullptr};
    CLI::Option* negation{nullptr};  ///< --no-NAME of a flag
    std::variant<std::string, int, double, bool, std::uint64_t> value;
  };
  std::vector<std::unique_ptr<Flag>> flags_;  // CLI11 keeps references to the values
  std::string preset_{"default"};
  CLI::Option* preset_option_{nullptr};
};

}  // namespace ompl_ddp::cli
