# Diffusion planner: v4, best-of-ten, segment-aware clearance guidance (ours; guidance=paper for the
# paper's 5 below 0.9 m), DDPM-64,
# max-exposure selection among segment-valid raw proposals, projection + A* repair.
defaults:
  - /guidance@guidance: segments_tight   # or paper, none, segments, ...
  - _self_
_target_: smelldiff.planning.diffusion.DiffusionPlanner
name: diffusion
model: v4             # a released checkpoint (v1, v3, v3_c32, v4) or a folder
samples: 10
ddim_steps: null      # e.g. 8 or 16 for DDIM
eta: 0.0
selection: max_exposure   # or first, shortest
seed: 0
repair: true
snap: false
backend: auto         # fused (one numba loop; v1 / v3, paper guidance), torch (sample_loop) or auto
