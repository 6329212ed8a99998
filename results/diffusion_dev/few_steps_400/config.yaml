paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  data:
    _target_: smelldiff.data.generate.DatasetSpec
    name: procedural_large
    out_dir: data/procedural_large
    n_layouts: 1000
    seed: 1
    shard_size: 50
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
  guidance:
    unguided:
      _target_: smelldiff.diffusion.guidance.Guidance
      scale: 0.0
    paper: null
    segments: null
    segments_tight: null
    segments_refined:
      _target_: smelldiff.diffusion.guidance.Guidance
      scale: 0.5
      activation: 0.38
      segment_points: 2
      last_steps: 16
      final_iterations: 32
    segments_recurrent: null
  _target_: smelldiff.eval.diffusion_heldout.DiffusionHeldOutSuite
  models:
  - v4_c128
  - v4_c128_student4
  best_of: 10
  best_of_guidance: segments_refined
  map_ablation: false
  samplers:
  - ddim_steps: 16
    eta: 1.0
    models:
    - v4_c128
  - ddim_steps: 6
    eta: 1.0
    models:
    - v4_c128
  - ddim_steps: 4
    eta: 1.0
    models:
    - v4_c128
  - ddim_steps: 3
    eta: 1.0
    models:
    - v4_c128
  - ddim_steps: 2
    eta: 1.0
    models:
    - v4_c128
  - ddim_steps: 4
    models:
    - v4_c128
  - ddim_steps: 16
    models:
    - v4_c128
  - eta: 1.0
    models:
    - v4_c128_student4
  requests: 400
  seed: 0
seed: 0
out_dir: results/diffusion_dev/few_steps_400
