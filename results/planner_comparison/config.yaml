paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  diffusion:
    guidance:
      _target_: smelldiff.diffusion.guidance.Guidance
      scale: 0.5
      activation: 0.38
      segment_points: 2
      last_steps: 16
      final_iterations: 32
    _target_: smelldiff.planning.diffusion.DiffusionPlanner
    model: v4_c128
    ddim_steps: 16
    eta: 1.0
    backend: openvino_bf16
    _partial_: true
  astar:
    _target_: smelldiff.planning.astar.AStarPlanner
    name: A*
  gas_astar:
    _target_: smelldiff.planning.astar.AStarPlanner
    name: gas A*
    gas_weight: 2.0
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
  models:
  - v1
  - v4
  - v4_c128
  samples: 10
  seed: 0
seed: 0
out_dir: results/planner_comparison
