# Diffusion planner as deployed: the v4 release, best of ten, segment-aware clearance guidance (ours;
# guidance=paper for the paper's 5 below 0.9 m), DDPM-64, max-exposure selection among segment-valid
# raw proposals, projection + A* repair keeping 0.1 m beyond the robot radius where the map allows.
# Fields and defaults (samples, ddim_steps, selection, repair, margin,
# backend, ...): smelldiff.planning.diffusion.DiffusionPlanner, the one place for them.
defaults:
  - /guidance@guidance: segments_refined   # or paper, none, segments, segments_tight, ...
  - _self_
_target_: smelldiff.planning.diffusion.DiffusionPlanner
model: v4             # a released checkpoint (v1, v3, v3_c32, v3_large, v4) or a folder
