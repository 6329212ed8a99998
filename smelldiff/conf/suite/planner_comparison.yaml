# Paper Table "Controlled planner comparison" (12 pairs, seed 0, planning_map; the paper's diffusion rows are v1).
# The diffusion rows are the planner as deployed (conf/planner/diffusion.yaml) with each model;
# the paper's guidance: guidance@suite.diffusion.guidance=paper.
defaults:
  - /planner@diffusion: diffusion
  - /planner@astar: astar
  - /planner@gas_astar: gas_astar
  - _self_
_target_: smelldiff.eval.diffusion_planning.PlannerComparisonSuite
world: planning_map
pairs: 12
min_distance: 3.0
pair_seed: 0
source: [2.0, 5.0, 0.5]     # the common gas source (m); uniform wind below (2-D mean-field plume)
wind: [0.5, -0.1]           # m/s
diffusivity: 0.1            # m^2/s, room-scale turbulent mixing for the common field
models: [v1, v4, v4_c128]
samples: 10
diffusion: {_partial_: true}   # built once per model
astar: {name: "A*"}
gas_astar: {name: "gas A*"}
seed: ${seed}
