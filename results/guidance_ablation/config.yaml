suite:
  _target_: smelldiff.eval.diffusion_planning.GuidanceAblationSuite
  scenes:
    scattered: 11
    cluttered: 12
  models:
  - v1
  - v3
  scales:
  - 0.0
  - 5.0
  seeds: 10
  min_distance: 6.0
seed: 0
out_dir: results/guidance_ablation
