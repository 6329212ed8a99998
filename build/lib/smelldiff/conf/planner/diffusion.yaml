# Diffusion planner (paper defaults): best-of-ten, clearance guidance 5 below 0.9 m, DDPM-64,
# max-exposure selection among segment-valid raw proposals, projection + A* repair.
defaults:
  - /guidance@guidance: paper
  - _self_
_target_: smelldiff.planning.diffusion.DiffusionPlanner
name: diffusion
model: v1             # checkpoints/v1 or checkpoints/v3, or a released-checkpoint folder
samples: 10
ddim_steps: null      # e.g. 8 or 16 for DDIM
eta: 0.0
selection: max_exposure   # or first, shortest
seed: 0
repair: true
snap: false
backend: auto         # fused (one numba loop; v1 / v3, paper guidance), torch (sample_loop) or auto
