suite:
  _target_: smelldiff.eval.diffusion_planning.DiffusionHeldOutSuite
  data:
    out_dir: data/procedural_paper
    val_fraction: 0.1
    seed: 0
  models:
  - v1
  - v3
  - v3_c32
  scales:
  - 0.0
  - 5.0
  requests: 100
  seed: 0
seed: 0
out_dir: results/diffusion_heldout
