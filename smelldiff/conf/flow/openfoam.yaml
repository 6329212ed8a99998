# OpenFOAM reference: simpleFoam, k-epsilon, 2-D one-cell-thick blockMesh case.
# Settings and their defaults: smelldiff.flow.backends.OpenFOAMFlow (speed, m/s; settings: the
# smelldiff.flow.openfoam.OpenFOAMSettings fields turbulence_intensity, mixing_length (m),
# max_iterations, residual, nu (m^2/s); cache), e.g. +flow.settings.max_iterations=5000.
_target_: smelldiff.flow.backends.OpenFOAMFlow
