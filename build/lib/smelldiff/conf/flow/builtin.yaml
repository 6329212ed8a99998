# Built-in steady Navier-Stokes (MAC grid, Newton) with a constant eddy viscosity from the inlet
# turbulence: nu_t = C_mu^(1/4) sqrt(1.5 (I U)^2) l_m  (0.0034 m^2/s at 1 m/s).
_target_: smelldiff.flow.backends.BuiltinFlow
speed: 1.0              # m/s at every inlet (paper: 0.1, 0.5, 1.0)
turbulence:
  intensity: 0.05       # I
  mixing_length: 0.1    # l_m, m
  nu_t: null            # m^2/s; set to override the formula
refine: 1               # solver cells per room cell along each axis
tol: 1.0e-8             # dimensionless Newton residual
max_newton: 30          # Newton steps per continuation stage
cache: true
