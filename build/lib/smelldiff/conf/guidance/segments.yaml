# Segment-aware clearance guidance (ours): the paper's step also at 4 points inside every segment,
# shared by the segment's waypoints with the interpolation weights, so a segment cutting a corner
# between two clear waypoints is pushed out.
_target_: smelldiff.diffusion.guidance.Guidance
segment_points: 4
