# @package _global_
# The released v4 checkpoint: python train.py experiment=v4
# Trained on procedural_large (1,000 layouts of another seed than procedural_paper, whose validation
# layouts the held-out suite uses). Batches of 16 layouts x 16 trajectories (the map encoder runs
# once per layout). Resume an interrupted run with ckpt_path=<run>/checkpoints/last.ckpt.
# The release was trained in three legs: 10 epochs (one cosine cycle, 10,540 steps); resumed from
# that run's last.ckpt with trainer.max_epochs=20, where the cosine schedule is recomputed for 20
# epochs, so the second leg is a warm restart at half the peak rate decaying to zero at step
# 21,080 (SGDR-style); then resumed from step 21,080 with trainer.max_epochs=25, a restart at a
# tenth of the peak rate decaying to zero at step 26,350, where the release was written (the
# third leg's first 420 steps ran under trainer.max_epochs=30, at a quarter of the peak rate,
# before it was restarted from step 21,500 with 25).
# Reproduce: python train.py experiment=v4 hydra.run.dir=outputs/train/v4, then twice
#   python train.py experiment=v4 hydra.run.dir=outputs/train/v4 trainer.max_epochs=<20, then 25>
#   ckpt_path=outputs/train/v4/checkpoints/last.ckpt
# Until step 22,000 the layout batch sampler was never told the epoch, so every epoch drew the
# first epoch's batch order and reflections; from step 22,000 each epoch draws its own (and a
# mid-epoch resume continues the epoch exactly). checkpoints/v4/last.ckpt is the run's final state:
# a further leg resumes from it with a larger trainer.max_epochs.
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
