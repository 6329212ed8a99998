# No guidance (the raw model).
_target_: smelldiff.diffusion.guidance.Guidance
scale: 0.0
