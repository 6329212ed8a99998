# Gas-guided A* (paper, Section "Costs, metrics, and validity"): w_g = 2.
_target_: smelldiff.planning.astar.AStarPlanner
name: gas_astar
gas_weight: 2.0
clearance_weight: 0.5      # cost 1 + 0.5 max(0, 1 - D / 0.60) + w_g (1 - C)
clearance_distance: 0.60   # m
shortcut: true
line_of_sight: continuous  # or grid (half-cell sampling)
snap: false                # true: snap a blocked start/goal to the nearest free cell
