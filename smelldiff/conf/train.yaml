# python train.py model=v1|v3 data=procedural_paper [overrides]; experiment=v1_paper reproduces a release
defaults:
  - paths: default
  - model: ???          # v1 | v3 | v4 (conf/model/)
  - data: ???           # procedural_paper | procedural_large | procedural_tiny (conf/data/)
  - loader: layout_groups
  - diffusion: ddpm64
  - trainer: default
  - logger: csv
  - _self_
  - experiment: null

seed: 0
threads: null       # torch CPU threads (null: torch's default)
ckpt_path: null     # a Lightning .ckpt to resume from
release_dir: null   # write the EMA weights as a released checkpoint (safetensors + metadata.json)
callbacks:
  checkpoint:
    _target_: lightning.pytorch.callbacks.ModelCheckpoint
    dirpath: ${hydra:runtime.output_dir}/checkpoints
    save_last: true
    save_top_k: 1
    monitor: val/loss
    mode: min
    every_n_epochs: 1

hydra:
  run:
    dir: ${paths.output_dir}/train/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: ${paths.output_dir}/train/multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
