# Released models on requests from layouts never seen in training (the validation split of
# procedural_paper), beside the straight line and the expert: python eval.py suite=diffusion_heldout
defaults:
  - /guidance@guidance.unguided: none
  - /guidance@guidance.paper: paper
  - /guidance@guidance.segments: segments
  - /guidance@guidance.segments_tight: segments_tight
  - _self_
_target_: smelldiff.eval.diffusion_heldout.DiffusionHeldOutSuite
data: {out_dir: "${paths.data_dir}/procedural_paper", val_fraction: 0.1, seed: 0}
models: [v1, v3, v4]
best_of: 10
best_of_guidance: segments_tight
map_ablation: true
ddim_steps: [8, 16]        # extra rows: DDIM samplers with best_of_guidance (latency lever)
requests: 100
seed: ${seed}
