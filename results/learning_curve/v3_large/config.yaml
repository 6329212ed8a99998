paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  data:
    _target_: smelldiff.data.generate.DatasetSpec
    name: procedural_paper
    out_dir: data/procedural_paper
    n_layouts: 250
    seed: 0
    shard_size: 25
    workers: 2
    expert:
      size:
      - 10.0
      - 6.0
      - 3.0
      resolution: 0.1
      cluttered_fraction: 0.5
      trajectories_per_layout: 300
      waypoints: 32
      min_distance: 3.0
      gas_guided_fraction: 0.5
      gas_weight: 2.0
      wind_speed:
      - 0.2
      - 1.0
      diffusivity: 0.0025
      max_attempts_factor: 4
    val_fraction: 0.1
  _target_: smelldiff.eval.learning_curve.LearningCurveSuite
  run_dir: outputs/train/v3_large
  requests: 100
  every: 6
  seed: 0
seed: 0
out_dir: results/learning_curve/v3_large
