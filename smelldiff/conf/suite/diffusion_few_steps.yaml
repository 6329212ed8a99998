# The deployed release at few network evaluations, against its distilled 4-step student, on the
# held-out requests of diffusion_heldout (python eval.py suite=diffusion_few_steps; the development
# split: data@suite.data=procedural_large out_dir=results/diffusion_dev/few_steps). Every row but
# the first two uses the deployed guidance (segments_refined).
defaults:
  - diffusion_heldout
  - _self_
_target_: smelldiff.eval.diffusion_heldout.DiffusionHeldOutSuite
models: [v4_c128, v4_c128_student4]
map_ablation: false
guidance:
  paper: null
  segments: null
  segments_tight: null
  segments_recurrent: null
samplers:
  - {ddim_steps: 16, eta: 1.0, models: [v4_c128]}   # DDPM-16, as deployed (float32)
  - {ddim_steps: 6, eta: 1.0, models: [v4_c128]}
  - {ddim_steps: 4, eta: 1.0, models: [v4_c128]}    # DDPM-4: the teacher's ancestral sampler on 4 steps
  - {ddim_steps: 3, eta: 1.0, models: [v4_c128]}
  - {ddim_steps: 2, eta: 1.0, models: [v4_c128]}
  - {ddim_steps: 4, models: [v4_c128]}              # DDIM-4, deterministic: what the student starts from
  - {ddim_steps: 16, models: [v4_c128]}             # DDIM-16, deterministic: what the student is taught
  - {eta: 1.0, models: [v4_c128_student4]}          # the student's steps with DDPM's noise
