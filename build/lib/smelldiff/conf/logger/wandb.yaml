# Optional: python train.py logger=wandb (offline unless logger.offline=false; pip install wandb)
_target_: lightning.pytorch.loggers.WandbLogger
project: smelldiffusion
save_dir: ${hydra:runtime.output_dir}
offline: true
