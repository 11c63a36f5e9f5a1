#include "ompl_ddp/sampling/option_table.h"

#include <stdexcept>

namespace ompl_ddp::sampling {

namespace {

using Options = SamplerOptions;

// Each field once: name, field, low, step, high.
const std::vector<SamplerParameter> kParameters{
    {"strategy", &Options::strategy},
    {"horizon", &Options::horizon, 2, 1, 4096},
    {"samples", &Options::samples, 1, 1, 1024},
    {"steps", &Options::steps, 1, 1, 100000},
    {"eta", &Options::eta, 0.0, 0.1, 1.0},
    {"guidance_scale", &Options::guidance_scale, 0.0, 0.1, 100.0},
    {"late_guidance_scale", &Options::late_guidance_scale, 0.0, 0.1, 100.0},
    {"guidance_switch", &Options::guidance_switch, 0.0, 0.01, 1.0},
    {"return_condition", &Options::return_condition, -1.5, 0.001, 0.5},
    {"start_repeats", &Options::start_repeats, 1, 1, 4095},
    {"goal_repeats", &Options::goal_repeats, 1, 1, 4095},
    {"cost_weight_ee", &Options::cost_weight_ee, 0.0, 0.00001, 1e6},
    {"cost_weight_collision", &Options::cost_weight_collision, 0.0, 0.0001, 1e6},
    {"collision_margin", &Options::collision_margin, 0.0, 0.001, 1.0},
    {"retime", &Options::retime},
    {"prefer_short", &Options::prefer_short},
    {"start_noise", &Options::start_noise, 0.001, 0.001, 1.0},
    {"harmonize", &Options::harmonize, 0, 1, 20},
    {"steer", &Options::steer, 0.0, 1.0, 1e6},
    {"seed", &Options::seed},
};

}  // namespace

const std::vector<SamplerParameter>& samplerParameters() { return kParameters; }

const SamplerParameter& samplerParameter(const std::string& name) {
  for (const auto& p : kParameters) {
    if (name == p.name) return p;
  }
  throw std::invalid_argument("no sampler option \"" + name + "\"");
}

}  // namespace ompl_ddp::sampling
