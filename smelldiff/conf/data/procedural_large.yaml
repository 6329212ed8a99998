# Our larger training set: 300,000 procedural A* trajectories over 1,000 layouts drawn from another seed
# than procedural_paper, so the held-out requests (procedural_paper validation layouts) stay unseen.
_target_: smelldiff.data.generate.DatasetSpec
name: procedural_large
out_dir: ${paths.data_dir}/procedural_large
n_layouts: 1000
seed: 1
shard_size: 50
workers: 2
expert:
  size: [10.0, 6.0, 3.0]
  resolution: 0.1
  cluttered_fraction: 0.5
  trajectories_per_layout: 300
  waypoints: 32
  min_distance: 3.0
  gas_guided_fraction: 0.5
  gas_weight: 2.0
  wind_speed: [0.2, 1.0]
  diffusivity: 0.0025
  max_attempts_factor: 4
val_fraction: 0.1        # of layouts, held out whole (the validation split)
