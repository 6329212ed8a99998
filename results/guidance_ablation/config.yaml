paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  guidance:
    unguided:
      _target_: smelldiff.diffusion.guidance.Guidance
      scale: 0.0
    guided:
      _target_: smelldiff.diffusion.guidance.Guidance
    refined:
      _target_: smelldiff.diffusion.guidance.Guidance
      scale: 0.5
      activation: 0.38
      segment_points: 2
      last_steps: 16
      final_iterations: 32
    ours:
      _target_: smelldiff.diffusion.guidance.Guidance
      scale: 0.5
      activation: 0.38
      segment_points: 4
      last_steps: 32
      final_iterations: 32
      smoothing: 1.0
      recurrence: 64
  _target_: smelldiff.eval.diffusion_planning.GuidanceAblationSuite
  scenes:
    scattered: 11
    cluttered: 12
  models:
  - v1
  - v3
  - v3_large
  - v4
  - v4_c128
  seeds: 10
  seed: 0
  min_distance: 6.0
seed: 0
out_dir: results/guidance_ablation
