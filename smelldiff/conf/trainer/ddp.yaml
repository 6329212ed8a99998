# Multi-GPU data parallel (Lightning DDP): python train.py trainer=ddp trainer.devices=4
defaults:
  - default
accelerator: gpu
devices: -1
strategy: ddp
sync_batchnorm: false
use_distributed_sampler: false   # the loader shards by rank itself (LayoutGroupSampler.shard)
