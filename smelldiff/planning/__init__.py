"""Route planners: A*, gas-guided A* and jump point search (uniform costs); the diffusion planner is
:mod:`smelldiff.planning.diffusion`. Common metrics and results."""

from smelldiff.planning.astar import AStarPlanner, astar_grid, grid_search
from smelldiff.planning.costs import cell_cost
from smelldiff.planning.metrics import PathEvaluator
from smelldiff.planning.result import PathMetrics, PlanningInputError, PlanResult

__all__ = ["AStarPlanner", "PathEvaluator", "PathMetrics", "PlanResult", "PlanningInputError", "astar_grid",
           "cell_cost", "grid_search"]
