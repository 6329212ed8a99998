# OpenFOAM reference: simpleFoam, k-epsilon, 2-D one-cell-thick blockMesh case.
_target_: smelldiff.flow.backends.OpenFOAMFlow
speed: 1.0
turbulence_intensity: 0.05
mixing_length: 0.1      # m
max_iterations: 3000
residual: 1.0e-5
cache: true
