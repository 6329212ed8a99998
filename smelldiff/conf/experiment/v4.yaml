# @package _global_
# The released v4 checkpoint: python train.py experiment=v4
# Trained on procedural_large (1,000 layouts of another seed than procedural_paper, whose validation
# layouts the held-out suite uses). Batches of 16 layouts x 16 trajectories (the map encoder runs
# once per layout). Resume an interrupted run with ckpt_path=<run>/checkpoints/last.ckpt.
# The release was trained in two legs: 10 epochs (one cosine cycle, 10,540 steps), then resumed
# from that run's last.ckpt with trainer.max_epochs=20: the cosine schedule is recomputed for 20
# epochs, so the second leg is a warm restart at half the peak rate decaying to zero at step
# 21,080 (SGDR-style), where the release was written. Reproduce: python train.py experiment=v4
# hydra.run.dir=outputs/train/v4, then python train.py experiment=v4 hydra.run.dir=outputs/train/v4
#   trainer.max_epochs=20 ckpt_path=outputs/train/v4/checkpoints/last.ckpt
# (the second leg was itself interrupted and resumed from its step checkpoints; a resume mid-epoch
# restarts that epoch's batch order). checkpoints/v4/last.ckpt is the run's state at step 21,080:
# a third leg resumes from it with a larger trainer.max_epochs.
defaults:
  - override /model: v4
  - override /data: procedural_large
seed: 0
release_dir: checkpoints/v4
trainer:
  max_epochs: 10
  val_check_interval: 0.25
  limit_val_batches: 24
callbacks:
  checkpoint:
    every_n_epochs: null
    every_n_train_steps: 250
    save_top_k: -1
    monitor: null
loader:
  batch_size: 256
  group_size: 16
threads: 1
