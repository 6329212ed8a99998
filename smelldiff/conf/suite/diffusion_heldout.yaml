# Released models on requests from layouts never seen in training (the data set's validation split).
_target_: smelldiff.eval.diffusion_planning.DiffusionHeldOutSuite
data: {out_dir: data/procedural_paper, val_fraction: 0.1, seed: 0}
models: [v1, v3, v3_c32]   # v3_c32: v3 with 32 channels (width ablation)
scales: [0.0, 5.0]
requests: 100
seed: ${seed}
