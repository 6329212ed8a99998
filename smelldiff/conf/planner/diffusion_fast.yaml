# The deployed diffusion planner (conf/planner/diffusion.yaml) on 4 network evaluations: the same
# release, guidance, selection and repair, DDPM's ancestral sampler on 4 strided steps (DDPM-4)
# instead of 16. Chosen on the development split (results/diffusion_dev/few_steps) as the fewest
# steps whose rows stay with DDPM-16's; the held-out rows are in results/diffusion_few_steps and
# the latency in results/benchmarks/diffusion_deployed.md.
defaults:
  - diffusion
  - _self_
ddim_steps: 4
