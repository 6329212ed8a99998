# Ours, chosen on the development split (cluttered procedural layouts 100-119, not the ablation's
# scenes): segments_refined's capped segment-aware step over the last 32 of the 64 denoising steps
# at 4 points inside each segment, made covariant (CHOMP's smoothing, lambda 1: a push bends the
# stretch around it instead of splitting neighbours across an obstacle), and every guided step done
# 16 times (self-recurrence: the model re-fits the route to what guidance moved; dev split, v3,
# cluttered: 3.32 % repaired with 8, 2.94 % with 16; python eval.py suite=guidance_dev). 32 + 16 x 31
# + 1 = 529 network evaluations a proposal against 64 (step 0 is not repeated), so the deployed
# planner keeps segments_refined.
_target_: smelldiff.diffusion.guidance.Guidance
scale: 0.5
activation: 0.38
segment_points: 4
last_steps: 32
final_iterations: 32
smoothing: 1.0
recurrence: 16
