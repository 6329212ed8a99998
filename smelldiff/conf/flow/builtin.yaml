# Built-in steady Navier-Stokes (MAC grid, Newton) with a constant eddy viscosity from the inlet
# turbulence: nu_t = C_mu^(1/4) sqrt(1.5 (I U)^2) l_m  (0.0034 m^2/s at 1 m/s).
# Settings and their defaults: smelldiff.flow.backends.BuiltinFlow (speed, m/s; turbulence: {intensity,
# mixing_length (m), nu_t (m^2/s, overrides the formula)}; refine; tol; max_newton; cache), e.g.
# +flow.turbulence.nu_t=0.01 or, where a suite sets it, suite.flow.speed=0.5.
_target_: smelldiff.flow.backends.BuiltinFlow
