# A Slurm cluster through submitit: python eval.py -m hydra/launcher=slurm hydra.launcher.partition=<p> ...
# Each job is one suite or training run; logs go to the sweep folder's .submitit/.
defaults:
  - submitit_slurm
timeout_min: 240
cpus_per_task: 8
gpus_per_node: 0
tasks_per_node: 1
mem_gb: 32
nodes: 1
