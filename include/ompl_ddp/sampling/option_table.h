// The sampler's options by name, described once: one entry per field of SamplerOptions with
// its name (DdpPlanner's parameter, the JSON key), the field and the range it may take.
// sampling::validate checks every number against it; DdpPlanner declares its parameters,
// checks its setters and reads and writes their text through it (planner/sampler_parameters.h).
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
};

/// Every field of SamplerOptions, in the order of the struct.
const std::vector<SamplerParameter>& samplerParameters();
/// The entry of that name; throws std::invalid_argument naming it.
const SamplerParameter& samplerParameter(const std::string& name);

}  // namespace ompl_ddp::sampling
