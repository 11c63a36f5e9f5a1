# Example planner parameters for ompl_ddp, in the layout of MoveIt's ompl_planning.yaml:
# each entry of planner_configs names a planner type and its parameters, which are handed as
# strings to planner->params().setParams(). ompl_ddp::planner::readPlannerConfig() reads one
# entry of this file; MoveIt itself only knows OMPL's built-in types, so there DdpPlanner must
# first be registered under its type name (PlanningContextManager::registerPlannerAllocator).
# Paths are relative to the working directory. The entry DDP is every DdpPlanner parameter at its
# default with its one-line description, as `ddp info --parameters --yaml` prints it (the test
# Parameters.ExampleFileEntryIsTheGeneratedOne keeps them equal); the others set a few.
planner_configs:
  DDP:
    type: ompl_ddp::planner::DdpPlanner
    max_batches: 0                      # batches one solve() may draw; 0 = until solved or out of time
    model_dir: models/scn1              # directory of dense.ckpt, sparse.ckpt and (for distilled) fast.ckpt, loaded for the scene (now, or when scene_file is set)
    scene_file: config/scenes/scn1.yaml # the scene file (YAML) whose world the sampler's cost guidance and checks use
    strategy: cfg-dense                 # which model and which guidance (docs/SAMPLING.md, "The five strategies")
    horizon: 128                        # T: a path has T + 1 states
    samples: 5                          # n paths sampled in one batch; the best of them is kept
    steps: 12                           # denoising steps, strided evenly over the model's K (K or more: the full DDPM); each costs 1 + harmonize network passes
    eta: 1                              # noise of the strided update: 1 the DDPM posterior's, 0 none (DDIM)
    guidance_scale: 3                   # classifier-free guidance weight w in the upper part of the chain (k >= guidance_switch (K - 1)), where the route forms
    late_guidance_scale: 1.2            # w below guidance_switch, where the states settle against the pinned ones (the paper's weight)
    guidance_switch: 0.5                # fraction of the chain where w changes; 0 = guidance_scale throughout
    return_condition: default           # scaled return c the model is conditioned on (docs/SCENES.md, "Rewards and returns"); default = the model's own
    start_repeats: 5                    # first states pinned to the start
    goal_repeats: 5                     # last states pinned to the goal
    cost_weight_ee: default             # w_ee of the end-effector cost guidance; default = the strategy's
    cost_weight_collision: default      # w_c of the collision cost guidance; default = the strategy's
    collision_margin: 0.03              # clearance (m) below which the collision cost acts
    margin: 0                           # best of n: clearance (m) a valid path keeps at every state and segment; DdpPlanner checks with its SpaceInformation (planner::useScene's margin, which ddp bench sets to this)
    retime: 0                           # spread the free states evenly in arc length along the sampled path (its geometry unchanged); off = the model's own timing
    prefer_short: 1                     # best of n: the shortest valid path; off = the valid one of highest dense return (Diffuser's choice)
    start_noise: 1                      # fraction of the chain run: 1 from pure noise, s < 1 from the straight segment noised to step s (K - 1) (SDEdit)
    route_start: 0                      # with start_noise < 1: the warm start is the scene's shortest free route (a grid search keeping route_clearance where it can), not the straight segment
    route_clearance: 0.025              # route_start: clearance (m) the route keeps beyond margin; where start or goal is nearer an obstacle, margin, else none
    harmonize: 3                        # extra noise-and-denoise passes of each step (RePaint's resampling)
    steer: 200                          # particle resampling after each step but the last two, by exp(-steer x the colliding fraction of each predicted path); 0 = off
    distilled: 0                        # the dense model's strategies sample from the distilled model fast.ckpt of the model directory (ddp distill; the preset distilled)
    seed: 0                             # random seed (DdpPlanner: drawn from ompl::RNG; its batch b uses seed + b)
  DDPSparse:
    type: ompl_ddp::planner::DdpPlanner
    model_dir: models/scn1
    scene_file: config/scenes/scn1.yaml
    strategy: cfg-sparse+cg
    return_condition: 0.0
  DDPFast:                             # the preset distilled: the student fast.ckpt, 7 passes of n paths (docs/PLANNER.md)
    type: ompl_ddp::planner::DdpPlanner
    model_dir: models/scn1
    scene_file: config/scenes/scn1.yaml
    distilled: 1
    steps: 4
    harmonize: 1
    guidance_scale: 1
    late_guidance_scale: 1
  DDPGeneralFast:                      # the preset general-fast: models/general from the scene's route, 7 passes of n paths (docs/GENERAL.md)
    type: ompl_ddp::planner::DdpPlanner
    model_dir: models/general
    cost_weight_collision: 0.003
    collision_margin: 0.02
    start_noise: 0.3
    route_start: 1
    steps: 4
    harmonize: 1
    guidance_scale: 1
    late_guidance_scale: 1
  RRTstarSeeded:
    type: ompl_ddp::planner::SeededRRTstar
    diffusion_ratio: 0.5                # fraction of samples drawn from the diffusion paths
    diffusion_spread: 0.01              # metres of jitter around them
    range: 0.0                          # RRT*'s own parameters work as usual (0 = automatic)
    goal_bias: 0.05
  InformedRRTstarSeededClearance:
    type: ompl_ddp::planner::SeededRRTstar     # with Informed RRT*'s settings below
    optimization_objective: ClearanceLengthObjective   # length + clearance (docs/PLANNER.md); not a planner parameter:
    clearance_weight: 1.0                # readPlannerConfig returns it for the problem (planner::makeObjective)
    clearance_reference: 0.1             # metres of clearance beyond which a state costs nothing extra
    informed_sampling: 1
    tree_pruning: 1
    pruned_measure: 1
    use_admissible_heuristic: 1
    sample_rejection: 0
    new_state_rejection: 0
  PRMSeeded:
    type: ompl_ddp::planner::SeededPRM
    diffusion_ratio: 0.5
    diffusion_spread: 0.01
    max_nearest_neighbors: 10
  RRTConnect:
    type: geometric::RRTConnect
    range: 0.0
