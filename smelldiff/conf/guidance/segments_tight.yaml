# Ours, chosen on the development split (procedural_large validation layouts, results/diffusion_dev):
# segment-aware guidance with a 0.4 m activation band (just beyond the 0.25 m robot radius and the
# half-cell inflation), scale 1, over the last 16 of the 64 steps. The paper's 0.9 m band pushes
# waypoints across narrow passages and, for v4, makes raw routes less valid and twice as long.
_target_: smelldiff.diffusion.guidance.Guidance
scale: 1.0
activation: 0.4
segment_points: 4
last_steps: 16
