# Paper Table "Guidance ablation": python eval.py suite=guidance_ablation (or -m ... seeds=...)
_target_: smelldiff.eval.diffusion_planning.GuidanceAblationSuite
scenes: {scattered: 11, cluttered: 12}   # procedural layout kind: layout seed (fixed endpoints per scene)
models: [v1, v3]
scales: [0.0, 5.0]
seeds: 10
min_distance: 6.0
