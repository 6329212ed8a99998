# @package _global_
# v4 at twice the temporal width (channels 128: 874k parameters, 0.76 s a training step on one CPU
# thread against v4's 0.50 s): does capacity lift held-out raw validity above v4's plateau (0.89),
# where v4's validation loss sits level with its training loss? One cosine cycle of 25 epochs
# (26,350 steps, about 5.5 h on a quiet thread), released to checkpoints/v4_c128 (the planner's
# default model):
#   python train.py experiment=v4_c128 hydra.run.dir=outputs/train/v4_c128
# resumed with ckpt_path=outputs/train/v4_c128/checkpoints/last.ckpt (a mid-epoch resume continues
# the epoch exactly); checkpoints/v4_c128/last.ckpt is the finished run's state, for a further leg.
defaults:
  - v4
model:
  network:
    channels: 128
trainer:
  max_epochs: 25
release_dir: checkpoints/v4_c128
