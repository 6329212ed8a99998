# Paper: 64 linearly spaced betas from 1e-4 to 0.02.
n_steps: 64
beta_start: 1.0e-4
beta_end: 0.02
