# Uniform wind for the planning and execution arenas (paper: no obstacle wakes there).
_target_: smelldiff.flow.backends.UniformFlow
velocity: [0.5, 0.0]    # m/s
