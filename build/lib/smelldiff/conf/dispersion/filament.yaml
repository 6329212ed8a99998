# GADEN-style filament model (defaults from GADEN's shipped example scenarios).
model: filament
filament:
  dt: 0.1               # s; rule: dt * max|wind| <= cell size
  release_rate: 10.0    # filaments / s
  ppm_centre: 10.0      # ppm at a filament centre at birth
  sigma0: 0.1           # m
  gamma: 1.0e-3         # m^2/s (GADEN: 10 cm^2/s)
  noise_std: 0.02       # m per step and axis
  buoyancy: true        # v_z = g (1 - SG) rho_air C 1e-6 / (18 mu)
  obstacle_mode: gaden  # gaden: skip blocked moves; slide: drop blocked components
averaging:
  duration: 300.0       # s simulated
  spin_up: 60.0         # s before averaging starts
  sample_every: 1.0     # s between averaged snapshots
  z: 0.5                # m, the sensing plane
