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
    source_term:
      advection: linear_upwind
      sigma: 0.0498
      temperature: 20.14
    second_look:
      when: 0.3
      radius: 0.8
      spacing: 0.2
      dwell: 3.0
    follower:
      tolerance: 0.1
  filament:
    _target_: smelldiff.dispersion.filaments.FilamentConfig
    dt: 0.05
  _target_: smelldiff.eval.gaden_agreement.GadenAgreementSuite
  cases:
  - ../shared/external/gaden/gaden_corridor_1.npz
  - ../shared/external/gaden/gaden_corridor_2.npz
  fit_case: corridor_1
  fit:
    gamma:
    - 0.00025
    - 0.0005
    - 0.001
    - 0.002
    - 0.004
    noise_std:
    - 0.005
    - 0.01
    - 0.02
    - 0.04
  averaging:
    duration: 420.0
    spin_up: 120.0
    sample_every: 1.0
  seed: 0
  lane_spacing: 0.5
  snapshot_period: 1.0
  heights_above_layer:
  - 0.0
  - 0.2
  - 0.4
seed: 0
out_dir: /tmp/runs/gaden_lu
