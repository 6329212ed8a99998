# Uniform wind for the planning and execution arenas (paper: no obstacle wakes there); its
# velocity (m/s) defaults to smelldiff.flow.backends.UniformFlow's (0.5, 0).
_target_: smelldiff.flow.backends.UniformFlow
