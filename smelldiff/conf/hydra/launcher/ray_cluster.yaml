# A Ray cluster through hydra-ray-launcher. Start or join one (`ray start --head` on the head node),
# then: python eval.py -m hydra/launcher=ray_cluster hydra.launcher.ray.init.address=<head>:6379 ...
# Each job is one suite or training run, placed on a worker with remote.num_cpus free cores.
# Needs Ray itself: pip install "smelldiff[ray]".
defaults:
  - ray
ray:
  init:
    address: auto          # the running cluster this machine belongs to
  remote:
    num_cpus: 8
    num_gpus: 0
