# Released models on requests from layouts never seen in training (the validation split of
# procedural_paper), beside the straight line and the expert: python eval.py suite=diffusion_heldout
defaults:
  - /data@data: procedural_paper
  - /guidance@guidance.unguided: none
  - /guidance@guidance.paper: paper
  - /guidance@guidance.segments: segments
  - /guidance@guidance.segments_tight: segments_tight
  - /guidance@guidance.segments_refined: segments_refined
  - /guidance@guidance.segments_recurrent: segments_recurrent
  - _self_
_target_: smelldiff.eval.diffusion_heldout.DiffusionHeldOutSuite
models: [v1, v3, v3_large, v4, v4_c128]
best_of: 10
best_of_guidance: segments_refined
map_ablation: true
samplers:                  # extra rows with best_of_guidance (the latency lever): fewer steps
  - {ddim_steps: 8}          # DDIM-8, deterministic
  - {ddim_steps: 16}         # DDIM-16
  - {ddim_steps: 16, eta: 1.0}   # DDPM-16: the ancestral sampler on 16 strided steps
  - {ddim_steps: 10, eta: 1.0}   # DDPM-10
  - {ddim_steps: 16, eta: 1.0, backend: openvino_bf16}   # the deployed planner (conf/planner/diffusion.yaml)
requests: 100
seed: ${seed}
