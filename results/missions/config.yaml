paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  mission:
    flow:
      _target_: smelldiff.flow.backends.BuiltinFlow
    planner:
      _target_: smelldiff.planning.astar.AStarPlanner
      snap: true
    filament:
      _target_: smelldiff.dispersion.filaments.FilamentConfig
    _target_: smelldiff.mission.mission.Mission
    world: reference_room
    sweep:
      speed: 0.5
      sample_rate: 2.0
      spin_up: 60.0
    zones: {}
    localise:
      estimator: source_term
      search_radius: 1.5
      threads: 1
    source_term: {}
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
      backend: auto
      snap: true
  _target_: smelldiff.eval.missions.MissionsSuite
  families:
  - name: reference_room
    world: reference_room
    flow: builtin
  - name: study_twin_blocks
    world: study_twin_blocks
    flow: builtin
  - name: study_cross_flow
    world: study_cross_flow
    flow: builtin
  - name: study_offset_vents
    world: study_offset_vents
    flow: builtin
  - name: arena
    world: arena
    flow: potential
    sweep_speed: 1.0
    lid: 1.2
  - name: procedural
    procedural: scattered
    flow: potential
  count: 155
  dev_percent: 30
  splits:
  - test
  speeds:
  - 0.1
  - 1.0
  gases:
  - methane
  - chlorine
  - ethanol
  - carbon_monoxide
  - ammonia
  - hydrogen_sulfide
  - helium
  - gasoline_vapor
  leak_spacing: 1.0
  spawn_distance: 2.0
  success_radius: 0.5
  workers: 2
  progress: true
  seed: 0
seed: 0
out_dir: results/missions
