# python train.py model=<name> data=<name> [overrides]
defaults:
  - _self_

seed: 0
ckpt_path: null     # a Lightning .ckpt to resume from
model: null         # LightningModule config (conf/model/)
data: null          # LightningDataModule config (conf/data/)
trainer:
  _target_: lightning.pytorch.Trainer
  max_epochs: 1
  accelerator: cpu
  devices: 1
  default_root_dir: ${hydra:runtime.output_dir}
  deterministic: true
callbacks: {}
logger: null

hydra:
  run:
    dir: outputs/train/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: outputs/train/multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
