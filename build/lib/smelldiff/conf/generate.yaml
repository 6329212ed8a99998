# python -m smelldiff.data.generate data=<name>
defaults:
  - data: procedural_tiny
  - _self_
seed: 0
hydra:
  run:
    dir: outputs/generate/${now:%Y-%m-%d_%H-%M-%S}
