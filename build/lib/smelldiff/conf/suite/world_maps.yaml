# Occupancy, inflation and clearance maps (with the serpentine sweep) of committed worlds.
_target_: smelldiff.eval.world_maps.WorldMapsSuite
worlds: []          # world names or YAML paths; empty = every committed world
lane_spacing: 0.5   # m between sweep lanes
sweep_height: 0.5   # m; the paper's fixed sensing plane
