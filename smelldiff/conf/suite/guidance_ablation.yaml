# Paper Table "Guidance ablation": python eval.py suite=guidance_ablation
# Sweep the guided arm: python eval.py -m suite=guidance_ablation guidance@suite.guidance.guided=paper,segments,segments_late
defaults:
  - /guidance@guidance.unguided: none
  - /guidance@guidance.guided: paper
  - /guidance@guidance.refined: segments_refined    # ours in one pass (the deployed planner's)
  - /guidance@guidance.ours: segments_recurrent      # ours: covariant and self-recurrent
  - _self_
_target_: smelldiff.eval.diffusion_planning.GuidanceAblationSuite
scenes: {scattered: 11, cluttered: 12}   # procedural layout kind: layout seed (fixed endpoints per scene)
models: [v1, v3, v3_large, v4, v4_c128]
seeds: 10
seed: ${seed}             # paired draws seed * 1000 + k, k < seeds
min_distance: 6.0
