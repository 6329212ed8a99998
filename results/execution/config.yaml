paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  mission:
    flow:
      _target_: smelldiff.flow.backends.PotentialFlow
    planner:
      _target_: smelldiff.planning.astar.AStarPlanner
      snap: true
    filament:
      _target_: smelldiff.dispersion.filaments.FilamentConfig
      obstacle_mode: slide
    _target_: smelldiff.mission.mission.Mission
    world: arena
    sweep:
      speed: 1.0
      sample_rate: 2.0
      spin_up: 60.0
    zones: {}
    localise:
      estimator: source_term
      search_radius: 1.5
    source_term:
      lid: 1.2
    second_look:
      when: 0.3
      radius: 0.8
      spacing: 0.2
      dwell: 3.0
    follower:
      tolerance: 0.1
    seed: 0
  planners:
    astar:
      _target_: smelldiff.planning.astar.AStarPlanner
      name: A*
      snap: true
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
      snap: true
  _target_: smelldiff.eval.execution.ExecutionSuite
  sources:
    chlorine:
    - 19.5
    - 10.0
    - 0.5
    ethanol:
    - 14.0
    - 14.0
    - 0.5
    methane:
    - 21.0
    - 6.0
    - 0.2
  queries:
    chlorine: the swimming-pool smell
    ethanol: the alcohol smell
    methane: a natural gas leak
  runs: 10
  video: true
seed: 0
out_dir: results/execution
