# A tiny set for tests: 6 layouts x 20 trajectories.
_target_: smelldiff.data.generate.DatasetSpec
name: procedural_tiny
out_dir: ${paths.data_dir}/procedural_tiny
n_layouts: 6
seed: 0
shard_size: 3
workers: 1
expert:
  size: [10.0, 6.0, 3.0]
  resolution: 0.1
  cluttered_fraction: 0.5
  trajectories_per_layout: 20
  waypoints: 32
  min_distance: 3.0
  gas_guided_fraction: 0.5
  gas_weight: 2.0
  wind_speed: [0.2, 1.0]
  diffusivity: 0.0025
  max_attempts_factor: 4
val_fraction: 0.34        # of layouts, held out whole (the validation split)
