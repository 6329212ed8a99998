# Segment-aware guidance weighted by (T - t) / T: weak while the sample is mostly noise.
_target_: smelldiff.diffusion.guidance.Guidance
segment_points: 4
ramp: true
