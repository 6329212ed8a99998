# Ours, chosen on the development split (cluttered procedural layouts 100-119, not the ablation's
# scenes): segments_refined's capped segment-aware step over the last 32 of the 64 denoising steps
# at 4 points inside each segment, made covariant (CHOMP's smoothing, lambda 1: a push bends the
# stretch around it instead of splitting neighbours across an obstacle), and every guided step done
# 64 times (self-recurrence: the model re-fits the route to what guidance moved). Dev split, v3,
# cluttered, repaired %: 3.32 with 8 repeats, 2.94 with 16, 2.45 with 32, 2.10 with 64 (python eval.py
# suite=guidance_dev suite.guidance.ours.recurrence=...; results/guidance_dev/recurrence/). Still
# falling at 64; it stops there for cost: 32 + 64 x 31 + 1 = 2017 network
# evaluations a proposal against 64 (step 0 is not repeated): a quality arm, so the deployed
# planner keeps segments_refined.
_target_: smelldiff.diffusion.guidance.Guidance
scale: 0.5
activation: 0.38
segment_points: 4
last_steps: 32
final_iterations: 32
smoothing: 1.0
recurrence: 64
