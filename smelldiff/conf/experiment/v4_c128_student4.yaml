# @package _global_
# A 4-step student of the deployed v4_c128 release (smelldiff.diffusion.distillation): started from
# the teacher's weights, it learns to do four of the teacher's deterministic DDIM-16 steps in one
# (multi-step time distillation: progressive distillation's target, Salimans and Ho 2022, with
# TRACT's k = 4 teacher steps per student step, Berthelot et al. 2023). Same data, loader groups and
# reflections as the teacher; half its batch (the teacher's four evaluations cost more than the
# student's own step). Released to checkpoints/v4_c128_student4; the planner samples it on its own
# steps (metadata sampling_steps, DDIM eta 0):
#   python train.py experiment=v4_c128_student4 hydra.run.dir=outputs/train/v4_c128_student4
# resumed with ckpt_path=outputs/train/v4_c128_student4/checkpoints/last.ckpt.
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
  limit_val_batches: 8
release_dir: checkpoints/v4_c128_student4
