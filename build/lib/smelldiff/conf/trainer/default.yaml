# Single device (CPU here, a GPU where one exists); see ddp.yaml for several GPUs.
_target_: lightning.pytorch.Trainer
accelerator: auto
devices: 1
max_epochs: 10
gradient_clip_val: 1.0
log_every_n_steps: 20
deterministic: true
default_root_dir: ${hydra:runtime.output_dir}
enable_progress_bar: true
