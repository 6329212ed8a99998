# Local parallel multirun (joblib, one process per job): python eval.py -m hydra/launcher=local ...
defaults:
  - joblib
n_jobs: 2
