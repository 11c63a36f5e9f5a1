# Example planner parameters for ompl_ddp, in the layout of MoveIt's ompl_planning.yaml:
# each entry of planner_configs names a planner type and its parameters, which are handed as
# strings to planner->params().setParams(). ompl_ddp::planner::readPlannerConfig() reads one
# entry of this file; MoveIt itself only knows OMPL's built-in types, so there DdpPlanner must
# first be registered under its type name (PlanningContextManager::registerPlannerAllocator).
# Paths are relative to the working directory.
planner_configs:
  DDP:
    type: ompl_ddp::planner::DdpPlanner
    model_dir: models/scn1              # dense.ckpt and sparse.ckpt, trained for the scene
    scene_file: config/scenes/scn1.yaml
    strategy: cfg-dense                 # cfg-dense, cfg-sparse, cg, cfg-dense+cg, cfg-sparse+cg
    horizon: 128                        # T: paths of T + 1 states
    samples: 5                          # n paths a batch (best-of-n)
    steps: 12                           # denoising steps, strided over the model's K
    harmonize: 3                        # extra noise-and-denoise passes of each step (RePaint)
    steer: 200                          # resample the n samples by their predicted collisions (0: off)
    eta: 1.0                            # strided-step noise: 1 DDPM-like, 0 DDIM
    guidance_scale: 3.0                 # classifier-free guidance weight w, upper half of the chain
    late_guidance_scale: 1.2            # w below guidance_switch (the paper's)
    guidance_switch: 0.5                # fraction of the chain; 0 = guidance_scale throughout
    return_condition: default           # scaled return c; default = dense -0.01, sparse 0
    start_repeats: 5
    goal_repeats: 5
    cost_weight_ee: default             # cg 0.001, cfg-*+cg 0.00003
    cost_weight_collision: 0.03
    collision_margin: 0.03
    retime: 0                           # 1: free states spread evenly along the sampled path
    prefer_short: 1                     # best-of-n: the shortest valid path (0: highest dense return)
    seed: 1
    max_batches: 0                      # 0 = until solved or out of time
  DDPSparse:
    type: ompl_ddp::planner::DdpPlanner
    model_dir: models/scn1
    scene_file: config/scenes/scn1.yaml
    strategy: cfg-sparse+cg
    return_condition: 0.0
  RRTstarSeeded:
    type: ompl_ddp::planner::SeededRRTstar
    diffusion_ratio: 0.5                # fraction of samples drawn from the diffusion paths
    diffusion_spread: 0.01              # metres of jitter around them
    range: 0.0                          # RRT*'s own parameters work as usual (0 = automatic)
    goal_bias: 0.05
  PRMSeeded:
    type: ompl_ddp::planner::SeededPRM
    diffusion_ratio: 0.5
    diffusion_spread: 0.01
    max_nearest_neighbors: 10
  RRTConnect:
    type: geometric::RRTConnect
    range: 0.0
