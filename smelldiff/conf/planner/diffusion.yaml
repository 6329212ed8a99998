# Diffusion planner as deployed: the v4_c128 release, best of ten, segment-aware clearance guidance
# (ours; guidance=paper for the paper's 5 below 0.9 m), the ancestral DDPM sampler on 16 of the 64
# steps (DDPM-16; ddim_steps=null for all 64; chosen on the development split,
# results/diffusion_dev/samplers), max-exposure selection among segment-valid raw proposals,
# projection + A* repair keeping 0.1 m beyond the robot radius where the map allows; the network
# runs in OpenVINO with bfloat16 products (openvino_bf16: held-out quality unchanged against float32,
# results/diffusion_heldout; float32 where the CPU has no bfloat16 units; backend=torch for eager).
# Fields and defaults (samples, selection, repair, margin, backend, ...):
# smelldiff.planning.diffusion.DiffusionPlanner, the one place for them.
defaults:
  - /guidance@guidance: segments_refined   # or paper, none, segments, segments_tight, ...
  - _self_
_target_: smelldiff.planning.diffusion.DiffusionPlanner
model: v4_c128         # a released checkpoint (v1, v3, v3_c32, v3_large, v4, v4_c128) or a folder
ddim_steps: 16
eta: 1.0               # 1: ancestral DDPM on the strided steps; 0: deterministic DDIM
backend: auto           # openvino_bf16 where the CPU has bfloat16 units, else openvino (float32); or torch, onnx, compile
