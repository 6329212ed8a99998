# Segment-aware guidance over the last 16 of the 64 denoising steps only (Motion Planning
# Diffusion guides the last quarter), while the sample is close to a route.
_target_: smelldiff.diffusion.guidance.Guidance
segment_points: 4
last_steps: 16
