# Steady advection-diffusion with K matched to the filament model (K = gamma/2 + s^2/(2 dt)).
model: mean_field
filament:               # the filament parameters K and the source strength are derived from
  dt: 0.1
  release_rate: 10.0
  ppm_centre: 10.0
  sigma0: 0.1
  gamma: 1.0e-3
  noise_std: 0.02
  buoyancy: true
  obstacle_mode: gaden
coarsen: 2              # solve on a grid 2x coarser than the room grid
drift_age: 30.0         # s; buoyant drift of a filament this old
z: 0.5                  # m
