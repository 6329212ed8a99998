# Held-out raw validity and validation loss against training steps, from one training run's
# checkpoints: python eval.py suite=learning_curve suite.run_dir=outputs/train/<run>
defaults:
  - /data@data: procedural_paper
  - _self_
_target_: smelldiff.eval.learning_curve.LearningCurveSuite
run_dir: ???
requests: 100
every: 1
seed: ${seed}
