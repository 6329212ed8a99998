# @package _global_
# The released v1 checkpoint: python train.py experiment=v1_paper
defaults:
  - override /model: v1
  - override /data: procedural_paper
seed: 0
release_dir: checkpoints/v1
trainer:
  max_epochs: 12
loader:
  batch_size: 256
threads: 2   # as the release was trained (results depend on the thread count at the last bit)
