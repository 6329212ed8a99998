paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  guidance:
    unguided:
      _target_: smelldiff.diffusion.guidance.Guidance
      scale: 0.0
    paper:
      _target_: smelldiff.diffusion.guidance.Guidance
    segments:
      _target_: smelldiff.diffusion.guidance.Guidance
      segment_points: 4
    late:
      _target_: smelldiff.diffusion.guidance.Guidance
      segment_points: 4
      last_steps: 16
  _target_: smelldiff.eval.diffusion_heldout.DiffusionHeldOutSuite
  data:
    out_dir: data/procedural_large
    val_fraction: 0.1
    seed: 1
  models:
  - v4
  best_of: 10
  best_of_guidance: segments
  map_ablation: false
  requests: 100
  seed: 0
seed: 0
out_dir: results/diffusion_dev
