// The sampler's options, described once: one entry per field of SamplerOptions with its name
// (DdpPlanner's parameter, the parameter file's key, the JSON key; the command-line flag is the
// name with dashes), the field, the range it may take and a one-line description. Its default
// is SamplerOptions{}'s. sampling::validate checks every number against it; DdpPlanner declares
// its parameters from it and reads and writes their text through it
// (planner/sampler_parameters.h); the ddp commands make their flags from it, and `ddp info
// --parameters` prints it as the Markdown table of docs/SAMPLING.md. Beside it: the named
// presets of the sampler.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::sampling {

/// One field of SamplerOptions.
struct SamplerParameter {
  using Options = SamplerOptions;
  using Field = std::variant<Strategy Options::*, int Options::*, double Options::*, std::optional<double> Options::*,
                             bool Options::*, std::uint64_t Options::*>;

  const char* name{""};  ///< parameter name and JSON key
  Field field{};
  /// Integers and real numbers (also an optional one) lie in [low, high]; step is the step of
  /// OMPL's range suggestion. Unused for the strategy, the flag and the seed (any 64-bit value).
  double low{0};
  double step{0};
  double high{0};
  const char* description{""};  ///< one line: the flags' help, the docs' table, the parameter file
};

/// Every field of SamplerOptions, in the order of the struct.
const std::vector<SamplerParameter>& samplerParameters();
/// The entry of that name; throws std::invalid_argument naming it.
const SamplerParameter& samplerParameter(const std::string& name);
/// "--name-with-dashes".
std::string flagName(const SamplerParameter& parameter);

/// A named set of sampler options.
struct SamplerPreset {
  const char* name{""};
  const char* description{""};
  SamplerOptions options;
};

/// "default": SamplerOptions{}, what `ddp plan`, `ddp eval` and DdpPlanner use. "paper": the
/// sampler of the paper's open-loop studies (`ddp report`). "loop": the closed loop's (`ddp
/// run`, `ddp experiment`). "general": a model of any scene's (models/general), which
/// DdpPlanner starts from with such a model. "fast": 12 network passes instead of 45, at
/// measured costs in quality. Why each differs: docs/SAMPLING.md, "Presets".
const std::vector<SamplerPreset>& samplerPresets();
/// The preset of that name; throws std::invalid_argument listing the known names.
const SamplerPreset& samplerPreset(const std::string& name);

}  // namespace ompl_ddp::sampling
