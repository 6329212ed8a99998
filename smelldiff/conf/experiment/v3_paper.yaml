# @package _global_
# The released v3 checkpoint: python train.py experiment=v3_paper
defaults:
  - override /model: v3
  - override /data: procedural_paper
seed: 0
release_dir: checkpoints/v3
trainer:
  max_epochs: 12
loader:
  batch_size: 256
threads: 1   # as the release was trained (results depend on the thread count at the last bit)
