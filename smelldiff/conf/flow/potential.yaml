# Potential flow from the room's inlets to its outlets: a wind that turns around walls and
# obstacles (zero normal velocity on every face) instead of blowing through them. Settings and
# their defaults: smelldiff.flow.backends.PotentialFlow (speed, m/s at every inlet; cache).
_target_: smelldiff.flow.backends.PotentialFlow
