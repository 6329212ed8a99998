# @package _global_
# A 4-step student of the deployed v4_c128 release (smelldiff.diffusion.distillation): started from
# the teacher's weights, it learns to do four of the teacher's deterministic DDIM-16 steps in one
# (multi-step time distillation: progressive distillation's target, Salimans and Ho 2022, with
# TRACT's k = 4 teacher steps per student step, Berthelot et al. 2023). Same data, loader groups and
# reflections as the teacher; half its batch (the teacher's four evaluations cost more than the
# student's own step); one cosine cycle of 600 steps (about 22 min on one CPU thread). Released to
# checkpoints/v4_c128_student4; the planner samples it on its own steps (metadata sampling_steps,
# DDIM eta 0; eta 1 adds DDPM's noise):
#   python train.py experiment=v4_c128_student4 hydra.run.dir=outputs/train/v4_c128_student4
# resumed with ckpt_path=outputs/train/v4_c128_student4/checkpoints/last.ckpt.
# It is not deployed: the teacher's own DDPM-4 (conf/planner/diffusion_fast.yaml) is better on the
# development split (results/diffusion_dev/few_steps). The teacher's deterministic sampler is what
# a student can learn, and it starts from N(0, I) at t = 63, where the 64-step schedule's
# alpha_bar is still 0.52 (x_63 is not noise alone; Lin et al. 2024): DDIM-16 gives 79/100 raw-valid
# single proposals there against DDPM-16's 97.
defaults:
  - v4_c128
model:
  _target_: smelldiff.diffusion.distillation.DistillationModule
  teacher: v4_c128
  teacher_steps: 16
  student_steps: 4
  lr: 2.0e-4
  warmup_steps: 200
loader:
  batch_size: 128
  group_size: 16
trainer:
  max_epochs: 1
  limit_train_batches: 600
  limit_val_batches: 8
release_dir: checkpoints/v4_c128_student4
