# Data parallel on the CPU (Lightning DDP, gloo): python train.py trainer=ddp_cpu [trainer.devices=2]
# Each process trains on its own disjoint share of the layout-grouped batches (the loader's sampler
# shards by rank itself: smelldiff.diffusion.datamodule.LayoutGroupSampler.shard).
defaults:
  - default
accelerator: cpu
devices: 2
strategy: ddp
use_distributed_sampler: false
