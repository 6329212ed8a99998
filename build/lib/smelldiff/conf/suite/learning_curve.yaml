# Held-out raw validity and validation loss against training steps, from one training run's
# checkpoints: python eval.py suite=learning_curve suite.run_dir=outputs/train/<run>
_target_: smelldiff.eval.learning_curve.LearningCurveSuite
run_dir: ???
data: {out_dir: "${paths.data_dir}/procedural_paper", val_fraction: 0.1, seed: 0}
requests: 100
every: 1
seed: ${seed}
