# Potential flow from the room's inlets to its outlets: a wind that turns around walls and
# obstacles (zero normal velocity on every face) instead of blowing through them. Settings and
# their defaults: smelldiff.flow.backends.PotentialFlow (speed, m/s at every inlet; speed_cap, the
# cap on cell-centre speeds as a multiple of it: inviscid flow is singular at convex corners; cache).
_target_: smelldiff.flow.backends.PotentialFlow
