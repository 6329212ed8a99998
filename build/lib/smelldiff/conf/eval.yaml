# python eval.py suite=<name> [overrides]; results go to results/<suite>/
defaults:
  - paths: default
  - suite: world_maps
  - _self_

seed: 0
out_dir: ${paths.results_dir}/${hydra:runtime.choices.suite}

hydra:
  run:
    dir: ${paths.output_dir}/eval/${hydra:runtime.choices.suite}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: ${paths.output_dir}/eval/multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
