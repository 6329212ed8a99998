# Ours, chosen on the development split (procedural_large validation layouts,
# results/diffusion_dev/refinement):
# segments_tight's segment-aware step, refined so that the last sample converges out of the robot's
# inflation: half the scale (0.5) for smaller steps that do not overshoot, a 0.38 m band (the 0.3 m
# inflation plus a margin for a segment crossing a cell corner), 2 points inside each segment, the
# last 16 of the 64 denoising steps, and 32 more steps after the last one (no network evaluations).
_target_: smelldiff.diffusion.guidance.Guidance
scale: 0.5
activation: 0.38
segment_points: 2
last_steps: 16
final_iterations: 32
