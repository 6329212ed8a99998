# The deployed diffusion planner (conf/planner/diffusion.yaml) on 4 network evaluations: the same
# release, guidance, selection and repair, DDPM's ancestral sampler on 4 strided steps (DDPM-4)
# instead of 16. Chosen on the development split (results/diffusion_dev/few_steps: the fewest steps
# with one proposal >= 94/100 and best of 10 >= 98/100 raw-valid; DDPM-4 95 and 99, DDPM-3 87 and
# 95). On the held-out layouts (results/diffusion_few_steps) it falls short of DDPM-16: one
# proposal 86/100 against 94, best of 10 97/100 against 98; latency in
# results/benchmarks/diffusion_deployed.md.
defaults:
  - diffusion
  - _self_
ddim_steps: 4
