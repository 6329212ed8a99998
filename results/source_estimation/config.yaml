paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  flow:
    _target_: smelldiff.flow.backends.BuiltinFlow
    speed: 1.0
    turbulence:
      intensity: 0.05
      mixing_length: 0.1
      nu_t: null
    refine: 1
    tol: 1.0e-08
    max_newton: 30
    cache: true
  filament:
    _target_: smelldiff.dispersion.filaments.FilamentConfig
    dt: 0.05
  _target_: smelldiff.eval.source_estimation.SourceEstimationSuite
  world: reference_room
  sources:
    methane:
    - 7.0
    - 1.2
    - 0.5
    chlorine:
    - 2.0
    - 4.8
    - 0.5
    carbon_monoxide:
    - 3.6
    - 3.2
    - 0.5
  reference:
    gas: ethanol
    source:
    - 3.7
    - 2.7
    - 0.5
  sweep:
    speed: 0.5
    sample_rate: 2.0
    spin_up: 60.0
    sensor: pid
    noise_std: 0.0
  zones:
    sigma: 0.25
    fraction: 0.3
    floor_ppm: 0.1
  lane_spacing: 0.5
  seed: 0
seed: 0
out_dir: results/source_estimation
