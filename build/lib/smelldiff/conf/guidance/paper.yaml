# The paper's clearance guidance: scale 5 below 0.9 m, waypoints only, after every denoising step
# (the defaults of smelldiff.diffusion.guidance.Guidance).
_target_: smelldiff.diffusion.guidance.Guidance
