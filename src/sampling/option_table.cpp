#include "ompl_ddp/sampling/option_table.h"

#include <stdexcept>

#include "ompl_ddp/util/named.h"

namespace ompl_ddp::sampling {

namespace {

using Options = SamplerOptions;

// Each field once: name, field, low, step, high, description.
const std::vector<SamplerParameter> kParameters{
    {"strategy", &Options::strategy, 0, 0, 0, "which model and which guidance (docs/SAMPLING.md, \"The five strategies\")"},
    {"horizon", &Options::horizon, 2, 1, 4096, "T: a path has T + 1 states"},
    {"samples", &Options::samples, 1, 1, 1024, "n paths sampled in one batch; the best of them is kept"},
    {"steps", &Options::steps, 1, 1, 100000,
     "denoising steps, strided evenly over the model's K (K or more: the full DDPM); each costs 1 + harmonize network passes"},
    {"eta", &Options::eta, 0.0, 0.1, 1.0, "noise of the strided update: 1 the DDPM posterior's, 0 none (DDIM)"},
    {"guidance_scale", &Options::guidance_scale, 0.0, 0.1, 100.0,
     "classifier-free guidance weight w in the upper part of the chain (k >= guidance_switch (K - 1)), where the route forms"},
    {"late_guidance_scale", &Options::late_guidance_scale, 0.0, 0.1, 100.0,
     "w below guidance_switch, where the states settle against the pinned ones (the paper's weight)"},
    {"guidance_switch", &Options::guidance_switch, 0.0, 0.01, 1.0,
     "fraction of the chain where w changes; 0 = guidance_scale throughout"},
    {"return_condition", &Options::return_condition, -1.5, 0.001, 0.5,
     "scaled return c the model is conditioned on (docs/SCENES.md, \"Rewards and returns\"); default = the model's own"},
    {"start_repeats", &Options::start_repeats, 1, 1, 4095, "first states pinned to the start"},
    {"goal_repeats", &Options::goal_repeats, 1, 1, 4095, "last states pinned to the goal"},
    {"cost_weight_ee", &Options::cost_weight_ee, 0.0, 0.00001, 1e6,
     "w_ee of the end-effector cost guidance; default = the strategy's"},
    {"cost_weight_collision", &Options::cost_weight_collision, 0.0, 0.0001, 1e6, "w_c of the collision cost guidance; default = the strategy's"},
    {"collision_margin", &Options::collision_margin, 0.0, 0.001, 1.0, "clearance (m) below which the collision cost acts"},
    {"margin", &Options::margin, 0.0, 0.001, 1.0,
     "best of n: clearance (m) a valid path keeps at every state and segment; DdpPlanner checks with its SpaceInformation (planner::useScene's margin, which ddp bench sets to this)"},
    {"retime", &Options::retime, 0, 0, 0,
     "spread the free states evenly in arc length along the sampled path (its geometry unchanged); off = the model's own timing"},
    {"prefer_short", &Options::prefer_short, 0, 0, 0,
     "best of n: the shortest valid path; off = the valid one of highest dense return (Diffuser's choice)"},
    {"start_noise", &Options::start_noise, 0.001, 0.001, 1.0,
     "fraction of the chain run: 1 from pure noise, s < 1 from the straight segment noised to step s (K - 1) (SDEdit)"},
    {"route_start", &Options::route_start, 0, 0, 0,
     "with start_noise < 1: the warm start is the scene's shortest free route (a grid search keeping route_clearance where it can), not the straight segment"},
    {"route_clearance", &Options::route_clearance, 0.0, 0.001, 0.2,
     "route_start: clearance (m) the route keeps beyond margin; where start or goal is nearer an obstacle, margin, else none"},
    {"harmonize", &Options::harmonize, 0, 1, 20, "extra noise-and-denoise passes of each step (RePaint's resampling)"},
    {"steer", &Options::steer, 0.0, 1.0, 1e6,
     "particle resampling after each step but the last two, by exp(-steer x the colliding fraction of each predicted path); 0 = off"},
    {"distilled", &Options::distilled, 0, 0, 0,
     "the dense model's strategies sample from the distilled model fast.ckpt of the model directory (ddp distill; the preset distilled)"},
    {"seed", &Options::seed, 0, 0, 0, "random seed (DdpPlanner: drawn from ompl::RNG; its batch b uses seed + b)"},
};

SamplerOptions paperOptions() {
  SamplerOptions o;
  o.guidance_scale = 1.2;
  o.guidance_switch = 0.0;  // one weight throughout
  o.retime = false;
  o.steer = 0.0;
  return o;
}

SamplerOptions loopOptions() {
  SamplerOptions o;
  o.prefer_short = false;
  o.steer = 0.0;
  return o;
}

SamplerOptions generalOptions() {
  SamplerOptions o;
  o.cost_weight_collision = 0.003;
  o.collision_margin = 0.02;
  o.start_noise = 0.3;  // from the route noised to step 0.3 (K - 1): the model smooths it and keeps it off the obstacles
  o.route_start = true;
  return o;
}

SamplerOptions generalFastOptions() {
  SamplerOptions o = generalOptions();
  o.guidance_scale = 1.0;  // the conditioned pass alone, 4 steps with 1 harmonizing pass: 7 passes of n
  o.late_guidance_scale = 1.0;
  o.steps = 4;
  o.harmonize = 1;
  return o;
}

SamplerOptions fastOptions() {
  SamplerOptions o;
  o.guidance_scale = 1.0;  // the conditioned pass alone: one pass of n a step
  o.late_guidance_scale = 1.0;
  o.steps = 6;
  o.harmonize = 1;
  return o;
}

SamplerOptions distilledOptions() {
  SamplerOptions o = fastOptions();
  o.distilled = true;  // the student with end input (ddp distill --end-input)
  o.steps = 4;
  return o;
}

const std::vector<SamplerPreset> kPresets{
    {"default", "the sampler's defaults: ddp plan, ddp eval, ddp bench, DdpPlanner (as --preset it changes nothing of a command's own)",
     SamplerOptions{}},
    {"paper", "the paper's open-loop studies (ddp report): w = 1.2 throughout, every sample denoised on its own", paperOptions()},
    {"loop", "the closed loop (ddp run, ddp experiment): best of n by dense return, no particle resampling", loopOptions()},
    {"general", "a model of any scene (models/general; DdpPlanner's default with one): from the scene's shortest route noised to 0.3 of the "
     "chain, a light collision cost (w_c 0.003 below 2 cm)",
     generalOptions()},
    {"general-fast",
     "the preset general in 7 network passes of n (w = 1, 4 steps with 1 harmonizing pass) instead of 45 of 2n: from the route the "
     "model only smooths it",
     generalFastOptions()},
    {"fast", "fewer passes: no guidance (w = 1, one pass a step), 6 steps with 1 harmonizing pass; about 7x faster, less valid in wall",
     fastOptions()},
    {"distilled",
     "the distilled model fast.ckpt (ddp distill --end-input) for the dense model's strategies: w = 1, 4 steps with 1 harmonizing "
     "pass (7 passes of n); in scn1, scn2 and wall as valid as the default (more in wall), 1.17-1.22x the shortest, smaller jumps, more clearance",
     distilledOptions()},
};

}  // namespace

const std::vector<SamplerParameter>& samplerParameters() { return kParameters; }

const SamplerParameter& samplerParameter(const std::string& name) { return util::findNamed(kParameters, name, "sampler option"); }

std::string flagName(const SamplerParameter& parameter) {
  std::string flag = std::string("--") + parameter.name;
  for (char& c : flag) {
    if (c == '_') c = '-';
  }
  return flag;
}

const std::vector<SamplerPreset>& samplerPresets() { return kPresets; }

const SamplerPreset& samplerPreset(const std::string& name) { return util::findNamed(kPresets, name, "sampler preset"); }

}  // namespace ompl_ddp::sampling
