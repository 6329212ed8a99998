# python eval.py suite=<name> [overrides]; results go to results/<suite>/
defaults:
  - suite: world_maps
  - _self_

seed: 0
out_dir: results/${hydra:runtime.choices.suite}

hydra:
  run:
    dir: outputs/eval/${hydra:runtime.choices.suite}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: outputs/eval/multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
