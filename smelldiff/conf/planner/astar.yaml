# Plain A* (paper, Section "Costs, metrics, and validity"): w_g = 0, cost 1 + 0.5 max(0, 1 - D / 0.60).
# Fields and defaults: smelldiff.planning.astar.AStarPlanner, the one place for them; set only what a
# configuration changes, e.g. planner: {line_of_sight: grid} or +planner.snap=true on the command line.
_target_: smelldiff.planning.astar.AStarPlanner
