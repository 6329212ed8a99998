# @package _global_
# v3 as the paper describes it (three map values read at each noisy waypoint), trained on v4's
# data for v4's first cycle: does training, not the architecture, hold the paper-faithful v3 at the
# straight line's validity (the v3 release: 3,156 steps on procedural_paper, 16 channels)? 64
# channels, v4's warm-up (500 steps) and EMA (0.999), one 10-epoch cosine cycle on procedural_large
# (10,540 steps, as v4's first leg):
#   python train.py experiment=v3_large hydra.run.dir=outputs/train/v3_large
# checkpoints/v3_large/last.ckpt is the run's final state: a further leg resumes from it with a
# larger trainer.max_epochs (as conf/experiment/v4.yaml describes).
defaults:
  - v4
  - override /model: v3
model:
  network:
    channels: 64
  warmup_steps: 500
  ema_decay: 0.999
trainer:
  max_epochs: 10
release_dir: checkpoints/v3_large
