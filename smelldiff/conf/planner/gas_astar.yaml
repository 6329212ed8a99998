# Gas-guided A* (paper, Section "Costs, metrics, and validity"): w_g = 2, cost 1 + 0.5 max(0, 1 - D / 0.60)
# + w_g (1 - C). Other fields and their defaults: smelldiff.planning.astar.AStarPlanner.
_target_: smelldiff.planning.astar.AStarPlanner
name: gas_astar
gas_weight: 2.0
