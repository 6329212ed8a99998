# python -m smelldiff.data.generate data=<name>
defaults:
  - paths: default
  - data: procedural_tiny
  - _self_
seed: 0
hydra:
  run:
    dir: ${paths.output_dir}/generate/${now:%Y-%m-%d_%H-%M-%S}
