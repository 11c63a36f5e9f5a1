// The sampler's options as OMPL parameters and JSON, through the one table of them
// (sampling/option_table.h): DdpPlanner declares its parameters, checks its setters and reads
// and writes their text here; the studies and the experiment write SamplerOptions as JSON.
// Also here: the table of DdpPlanner's own parameters, and both tables as the docs' Markdown
// and the parameter file's entry.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ompl_ddp/sampling/option_table.h"
#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::planner {

/// The table lives in sampling/ (sampling::validate reads it); these names are its view here.
using sampling::SamplerParameter;
using sampling::samplerParameter;
using sampling::samplerParameters;

/// The range suggestion of the declared parameter: "low:step:high", or the strategy names
/// separated by commas.
std::string rangeSuggestion(const SamplerParameter& parameter);
/// The field as the parameter's text: a strategy name, a number, "default" for an unset
/// return condition, 0 or 1 for the flag.
std::string parameterText(const sampling::SamplerOptions& options, const SamplerParameter& parameter);

/// Sets the field from the parameter's text: the whole text must be a value of the field's
/// type in its range ("default", "" or "nan" unset the return condition). Throws
/// std::invalid_argument "<who>: parameter '<name>' <requirement>, got <value>"; `options` is
/// unchanged then.
void setParameterText(sampling::SamplerOptions& options, const SamplerParameter& parameter, const std::string& text,
                      const std::string& who);

/// Sets an integer field (also the flag, 0 or 1) or a real field (also the return condition:
/// NaN unsets it) from a number, checked against the range; throws like setParameterText.
void setParameter(sampling::SamplerOptions& options, const SamplerParameter& parameter, double value, const std::string& who);

/// One of DdpPlanner's own parameters (those that are not sampler options).
struct PlannerParameter {
  const char* name{""};
  const char* type{""};  ///< "unsigned" (in [low, high]) or "path"
  double low{0};
  double high{0};
  const char* default_text{""};
  const char* description{""};  ///< one line
};
/// max_batches, model_dir, scene_file.
const std::vector<PlannerParameter>& plannerParameters();
const PlannerParameter& plannerParameter(const std::string& name);

/// Both tables as Markdown (flag, parameter, range, default, meaning): `ddp info --parameters`,
/// the table of docs/SAMPLING.md.
std::string parametersMarkdown();
/// A DdpPlanner entry of the planner parameter file (config/ompl_planning.yaml, in MoveIt's
/// layout): every parameter at its default with its description as a comment, the model
/// directory and scene file given. `ddp info --parameters --yaml`.
std::string parameterFileEntry(const std::string& name, const std::string& model_dir, const std::string& scene_file);

}  // namespace ompl_ddp::planner

namespace ompl_ddp::sampling {

/// The strategy's name; reading an unknown name throws std::invalid_argument listing the known.
void to_json(nlohmann::json& j, Strategy strategy);
void from_json(const nlohmann::json& j, Strategy& strategy);

/// Every field under its parameter name (samplerParameters()): the strategy by name, an unset
/// return condition as null. Reading leaves the fields whose key is missing as they were, and
/// does not check ranges (sampling::validate does).
void to_json(nlohmann::json& j, const SamplerOptions& options);
void from_json(const nlohmann::json& j, SamplerOptions& options);

}  // namespace ompl_ddp::sampling
