paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  guidance:
    unguided:
      _target_: smelldiff.diffusion.guidance.Guidance
      scale: 0.0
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
      recurrence: 32
  _target_: smelldiff.eval.diffusion_planning.GuidanceAblationSuite
  scenes:
    cluttered:
    - 100
    - 101
    - 102
    - 103
    - 104
    - 105
    - 106
    - 107
    - 108
    - 109
    - 110
    - 111
    - 112
    - 113
    - 114
    - 115
    - 116
    - 117
    - 118
    - 119
  models:
  - v3
  seeds: 5
  seed: 7
  min_distance: 6.0
seed: 0
out_dir: results/guidance_dev/recurrence
