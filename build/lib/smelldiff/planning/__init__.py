"""Route planners: A*, gas-guided A* (and, later, diffusion), with common metrics."""

from smelldiff.planning.astar import AStarPlanner, astar_grid
from smelldiff.planning.costs import cell_cost
from smelldiff.planning.metrics import PathEvaluator
from smelldiff.planning.result import PathMetrics, PlanningInputError, PlanResult

__all__ = ["AStarPlanner", "PathEvaluator", "PathMetrics", "PlanResult", "PlanningInputError", "astar_grid",
           "cell_cost"]
