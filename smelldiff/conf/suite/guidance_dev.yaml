# The development split of the guidance ablation, where its guidance settings are chosen: the same
# suite on procedural layouts other than the ablation's scenes (scattered 11, cluttered 12), one
# request each, 5 paired draws per layout: python eval.py suite=guidance_dev
defaults:
  - guidance_ablation
  - _self_
_target_: smelldiff.eval.diffusion_planning.GuidanceAblationSuite
scenes:
  scattered: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109]
  cluttered: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114, 115, 116, 117, 118, 119]
seeds: 5
seed: 7                   # draws 7000 + k
