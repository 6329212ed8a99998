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
    segments_tight:
      _target_: smelldiff.diffusion.guidance.Guidance
      scale: 1.0
      activation: 0.4
      segment_points: 4
      last_steps: 16
  _target_: smelldiff.eval.diffusion_heldout.DiffusionHeldOutSuite
  data:
    out_dir: data/procedural_paper
    val_fraction: 0.1
    seed: 0
  models:
  - v1
  - v3
  - v4
  best_of: 10
  best_of_guidance: segments_tight
  map_ablation: true
  ddim_steps:
  - 8
  - 16
  requests: 100
  seed: 0
seed: 0
out_dir: results/diffusion_heldout
