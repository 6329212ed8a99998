# A Ray instance started on this machine for the sweep (no cluster needed), through hydra-ray-launcher:
# python eval.py -m hydra/launcher=ray_local ... Each job takes remote.num_cpus cores.
# Needs Ray itself: pip install "smelldiff[ray]" (make test installs it).
defaults:
  - ray
ray:
  init:
    address: null          # start a local Ray instance
  remote:
    num_cpus: 1
    num_gpus: 0
