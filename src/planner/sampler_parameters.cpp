#include "ompl_ddp/planner/sampler_parameters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include <nlohmann/json.hpp>
#include <ompl/util/String.h>

#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/named.h"
#include "ompl_ddp/util/parse.h"
#include "parameters.h"

namespace ompl_ddp::planner {

namespace {

using Options = sampling::SamplerOptions;


template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::string quoted(const std::string& text) { return "\"" + text + "\""; }

std::string integerRange(const SamplerParameter& p) {
  return "[" + std::to_string(static_cast<long long>(p.low)) + ", " + std::to_string(static_cast<long long>(p.high)) + "]";
}

std::string realRange(const SamplerParameter& p) { return "[" + ompl::toString(p.low) + ", " + ompl::toString(p.high) + "]"; }

// Text that is not a number says what the parameter takes ("must be an integer in [2, 4096]");
// a number out of range, from a setter, says where it must lie ("must be in [2, 4096]").
constexpr const char* kFromText = "must be ";
constexpr const char* kFromSetter = "must be in ";

void setInteger(Options& o, int Options::*field, const SamplerParameter& p, long long v, const std::string& who,
                const std::string& requirement) {
  if (v < static_cast<long long>(p.low) || v > static_cast<long long>(p.high)) {
    detail::badParameter(who, p.name, requirement + integerRange(p), std::to_string(v));
  }
  o.*field = static_cast<int>(v);
}

void checkReal(const SamplerParameter& p, double v, const std::string& who, const std::string& requirement) {
  if (!std::isfinite(v) || v < p.low || v > p.high) detail::badParameter(who, p.name, requirement + realRange(p), ompl::toString(v));
}

}  // namespace


std::string rangeSuggestion(const SamplerParameter& p) {
  return std::visit(Overloaded{[](sampling::Strategy Options::*) {
                                 std::string names;
                                 for (auto s : sampling::allStrategies()) names += (names.empty() ? "" : ",") + std::string(sampling::toString(s));
                                 return names;
                               },
                               [&](int Options::*) {
                                 return std::to_string(static_cast<long long>(p.low)) + ":1:" + std::to_string(static_cast<long long>(p.high));
                               },
                               [](bool Options::*) { return std::string("0:1:1"); },
                               [](std::uint64_t Options::*) {
                                 return "0:1:" + std::to_string(std::numeric_limits<std::uint64_t>::max());
                               },
                               [&](auto) { return ompl::toString(p.low) + ":" + ompl::toString(p.step) + ":" + ompl::toString(p.high); }},
                    p.field);
}

std::string parameterText(const Options& o, const SamplerParameter& p) {
  return std::visit(Overloaded{[&](sampling::Strategy Options::*f) { return std::string(sampling::toString(o.*f)); },
                               [&](int Options::*f) { return std::to_string(o.*f); },
                               [&](double Options::*f) { return ompl::toString(o.*f); },
                               [&](std::optional<double> Options::*f) {
                                 return (o.*f) ? ompl::toString(*(o.*f)) : std::string("default");
                               },
                               [&](bool Options::*f) { return std::string((o.*f) ? "1" : "0"); },
                               [&](std::uint64_t Options::*f) { return std::to_string(o.*f); }},
                    p.field);
}

void setParameterText(Options& options, const SamplerParameter& p, const std::string& text, const std::string& who) {
  Options o = options;
  std::visit(Overloaded{[&](sampling::Strategy Options::*f) {
                          try {
                            o.*f = sampling::strategyFromString(text);
                          } catch (const std::invalid_argument& e) {
                            throw std::invalid_argument(who + ": parameter '" + p.name + "': " + e.what());
                          }
                        },
                        [&](int Options::*f) {
                          const std::optional<std::int64_t> v = util::parseInteger(text);
                          const std::string requirement = std::string(kFromText) + "an integer in ";
                          if (!v) detail::badParameter(who, p.name, requirement + integerRange(p), quoted(text));
                          setInteger(o, f, p, *v, who, requirement);
                        },
                        [&](double Options::*f) {
                          const std::optional<double> v = util::parseReal(text);
                          const std::string requirement = std::string(kFromText) + "a number in ";
                          if (!v) detail::badParameter(who, p.name, requirement + realRange(p), quoted(text));
                          checkReal(p, *v, who, requirement);
                          o.*f = *v;
                        },
                        [&](std::optional<double> Options::*f) {
                          if (text.empty() || text == "default" || text == "nan") {
                            (o.*f).reset();
                            return;
                          }
                          const std::optional<double> v = util::parseReal(text);
                          if (!v) detail::badParameter(who, p.name, "must be a number or \"default\"", quoted(text));
                          checkReal(p, *v, who, kFromSetter);
                          o.*f = *v;
                        },
                        [&](bool Options::*f) {
                          const std::optional<std::int64_t> v = util::parseInteger(text);
                          if (!v || (*v != 0 && *v != 1)) detail::badParameter(who, p.name, "must be an integer in [0, 1]", quoted(text));
                          o.*f = *v == 1;
                        },
                        [&](std::uint64_t Options::*f) {
                          const std::optional<std::uint64_t> v = util::parseUnsigned(text);
                          if (!v) detail::badParameter(who, p.name, "must be an unsigned integer", quoted(text));
                          o.*f = *v;
                        }},
             p.field);
  options = o;
}

void setParameter(Options& options, const SamplerParameter& p, double value, const std::string& who) {
  std::visit(Overloaded{[&](int Options::*f) {
                          if (!(value >= static_cast<double>(std::numeric_limits<long long>::min()) &&
                                value <= static_cast<double>(std::numeric_limits<long long>::max()))) {
                            detail::badParameter(who, p.name, kFromSetter + integerRange(p), ompl::toString(value));
                          }
                          setInteger(options, f, p, static_cast<long long>(value), who, kFromSetter);
                        },
                        [&](double Options::*f) {
                          checkReal(p, value, who, kFromSetter);
                          options.*f = value;
                        },
                        [&](std::optional<double> Options::*f) {
                          if (std::isnan(value)) {
                            (options.*f).reset();
                            return;
                          }
                          checkReal(p, value, who, kFromSetter);
                          options.*f = value;
                        },
                        [&](bool Options::*f) { options.*f = value != 0.0; },
                        [&](auto) { throw std::logic_error(std::string("setParameter: ") + p.name + " is not a number"); }},
             p.field);
}

namespace {

const std::vector<PlannerParameter> kPlannerParameters{
    {"max_batches", "unsigned", 0, 1000000, "0", "batches one solve() may draw; 0 = until solved or out of time"},
    {"model_dir", "path", 0, 0, "", "directory of dense.ckpt, sparse.ckpt and (for distilled) fast.ckpt, loaded for the scene (now, or when scene_file is set)"},
    {"scene_file", "path", 0, 0, "", "the scene file (YAML) whose world the sampler's cost guidance and checks use"},
};

// %g without the exponent's sign and zeros: 1e6, 3e-5.
std::string number(double v) {
  std::string text = util::format("%g", v);
  const auto e = text.find('e');
  if (e == std::string::npos) return text;
  std::string exponent = text.substr(e + 1);
  const bool negative = exponent[0] == '-';
  exponent = exponent.substr(exponent.find_first_not_of("+-0"));
  return text.substr(0, e + 1) + (negative ? "-" : "") + exponent;
}

std::string rangeText(const SamplerParameter& p) {
  return std::visit(Overloaded{[](sampling::Strategy Options::*) {
                                 std::string names;
                                 for (auto s : sampling::allStrategies()) names += (names.empty() ? "" : ", ") + std::string(sampling::toString(s));
                                 return names;
                               },
                               [&](int Options::*) { return "integer, " + number(p.low) + "–" + number(p.high); },
                               [&](double Options::*) { return "real, " + number(p.low) + "–" + number(p.high); },
                               [&](std::optional<double> Options::*) {
                                 return "real, " + number(p.low) + "–" + number(p.high) + ", or `default`";
                               },
                               [](bool Options::*) { return std::string("0 or 1"); },
                               [](std::uint64_t Options::*) { return std::string("unsigned 64-bit"); }},
                    p.field);
}

// The default in words; an unset option says what it resolves to.
std::string defaultText(const SamplerParameter& p) {
  const Options defaults;
  if (std::string(p.name) == "return_condition" && !defaults.return_condition) {
    return "dense " + number(sampling::defaultReturnCondition(scene::RewardType::Dense)) + ", sparse " +
           number(sampling::defaultReturnCondition(scene::RewardType::Sparse));
  }
  // The cost weights: each strategy's that uses the cost.
  const auto weights = [&](double (*weight)(const Options&)) {
    std::string text;
    for (auto s : sampling::allStrategies()) {
      Options o = defaults;
      o.strategy = s;
      const double w = weight(o);
      if (w > 0) text += (text.empty() ? "" : ", ") + std::string(sampling::toString(s)) + " " + number(w);
    }
    return text;
  };
  if (std::string(p.name) == "cost_weight_ee" && !defaults.cost_weight_ee) return weights(sampling::endEffectorWeight);
  if (std::string(p.name) == "cost_weight_collision" && !defaults.cost_weight_collision) return weights(sampling::collisionWeight);
  if (std::holds_alternative<bool Options::*>(p.field)) return parameterText(defaults, p) == "1" ? "on" : "off";
  if (std::holds_alternative<double Options::*>(p.field)) return number(defaults.*std::get<double Options::*>(p.field));
  return parameterText(defaults, p);
}

std::string flagText(const SamplerParameter& p) {
  const std::string flag = sampling::flagName(p);
  if (std::holds_alternative<bool Options::*>(p.field)) return "`" + flag + "` / `--no-" + flag.substr(2) + "`";
  return "`" + flag + "`";
}

}  // namespace

const std::vector<PlannerParameter>& plannerParameters() { return kPlannerParameters; }

const PlannerParameter& plannerParameter(const std::string& name) { return util::findNamed(kPlannerParameters, name, "DdpPlanner parameter"); }

std::string parametersMarkdown() {
  std::string out = "| flag | parameter | range | default | meaning |\n| --- | --- | --- | --- | --- |\n";
  for (const auto& p : samplerParameters()) {
    out += "| " + flagText(p) + " | `" + p.name + "` | " + rangeText(p) + " | " + defaultText(p) + " | " + p.description + " |\n";
  }
  for (const auto& p : kPlannerParameters) {
    const std::string range = std::string(p.type) == "path" ? "path" : "integer, " + number(p.low) + "–" + number(p.high);
    out += std::string("| (DdpPlanner only) | `") + p.name + "` | " + range + " | " + (*p.default_text ? p.default_text : "—") +
           " | " + p.description + " |\n";
  }
  return out;
}

std::string parameterFileEntry(const std::string& name, const std::string& model_dir, const std::string& scene_file) {
  const Options defaults;
  std::string out = "  " + name + ":\n    type: ompl_ddp::planner::DdpPlanner\n";
  const auto line = [&](const std::string& key, const std::string& value, const std::string& comment) {
    std::string text = "    " + key + ": " + value;
    text.resize(std::max<std::size_t>(text.size() + 1, 40), ' ');
    out += text + "# " + comment + "\n";
  };
  for (const auto& p : kPlannerParameters) {
    const std::string key = p.name;
    line(key, key == "model_dir" ? model_dir : key == "scene_file" ? scene_file : std::string(p.default_text), p.description);
  }
  for (const auto& p : samplerParameters()) line(p.name, parameterText(defaults, p), p.description);
  return out;
}

}  // namespace ompl_ddp::planner

namespace ompl_ddp::sampling {

void to_json(nlohmann::json& j, Strategy strategy) { j = toString(strategy); }

void from_json(const nlohmann::json& j, Strategy& strategy) { strategy = strategyFromString(j.get<std::string>()); }

void to_json(nlohmann::json& j, const SamplerOptions& o) {
  j = nlohmann::json::object();
  for (const auto& p : planner::samplerParameters()) {
    nlohmann::json& v = j[p.name];
    std::visit(planner::Overloaded{[&](std::optional<double> SamplerOptions::*f) {
                                     if (o.*f) {
                                       v = *(o.*f);
                                     } else {
                                       v = nullptr;
                                     }
                                   },
                                   [&](auto f) { v = o.*f; }},
               p.field);
  }
}

void from_json(const nlohmann::json& j, SamplerOptions& o) {
  for (const auto& p : planner::samplerParameters()) {
    const auto it = j.find(p.name);
    if (it == j.end()) continue;
    std::visit(planner::Overloaded{[&](std::optional<double> SamplerOptions::*f) {
                                     if (it->is_null()) {
                                       (o.*f).reset();
                                     } else {
                                       o.*f = it->get<double>();
                                     }
                                   },
                                   [&](auto f) { it->get_to(o.*f); }},
               p.field);
  }
}

}  // namespace ompl_ddp::sampling
