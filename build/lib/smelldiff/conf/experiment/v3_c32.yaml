# @package _global_
# The released v3_c32 checkpoint (v3 with 32 channels, the width ablation): python train.py experiment=v3_c32
defaults:
  - v3_paper
model:
  network:
    channels: 32
release_dir: checkpoints/v3_c32
