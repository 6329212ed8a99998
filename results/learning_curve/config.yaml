paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  _target_: smelldiff.eval.learning_curve.LearningCurveSuite
  run_dir: outputs/train/v4
  data:
    out_dir: data/procedural_paper
    val_fraction: 0.1
    seed: 0
  requests: 100
  every: 2
  seed: 0
seed: 0
out_dir: results/learning_curve
