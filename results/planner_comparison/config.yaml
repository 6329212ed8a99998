suite:
  _target_: smelldiff.eval.diffusion_planning.PlannerComparisonSuite
  world: planning_map
  pairs: 12
  min_distance: 3.0
  pair_seed: 0
  source:
  - 2.0
  - 5.0
  - 0.5
  wind:
  - 0.5
  - -0.1
  diffusivity: 0.1
  model: v1
  samples: 10
  guidance: 5.0
  seed: 0
seed: 0
out_dir: results/planner_comparison
