"""A* and gas-guided A* on the inflated occupancy grid (paper, Section "Costs, metrics, and validity").

8-connected search without corner cutting (a diagonal move needs both side cells free); each
move costs its step length times the cost of the entered cell (``planning.costs.cell_cost``).
The heuristic is the octile distance times the smallest cell cost on the map, which is
admissible and consistent, so the first expansion of the goal is optimal. The core is compiled
with numba and uses an indexed binary heap with decrease-key (each open cell sits in the heap once).
Where every free cell costs the same, :func:`grid_search` runs jump point search instead
(:mod:`smelldiff.planning.jump_point`): the same optimal cost, far fewer expansions.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numba
import numpy as np

from smelldiff.planning.costs import cell_cost
from smelldiff.planning.jump_point import jump_point_grid, octile
from smelldiff.planning.metrics import PathEvaluator
from smelldiff.planning.result import PlanningInputError, PlanResult
from smelldiff.planning.shortcut import shortcut_path
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.segments import path_valid

_DY = np.array([0, 1, 0, -1, 1, 1, -1, -1], dtype=np.int64)
_DX = np.array([1, 0, -1, 0, 1, -1, 1, -1], dtype=np.int64)
_SQRT2 = math.sqrt(2.0)


@numba.njit(cache=True)
def _sift_up(keys, nodes, pos, i):
    key = keys[i]
    node = nodes[i]
    while i > 0:
        p = (i - 1) >> 1
        if keys[p] <= key:
            break
        keys[i] = keys[p]
        nodes[i] = nodes[p]
        pos[nodes[i]] = i
        i = p
    keys[i] = key
    nodes[i] = node
    pos[node] = i


@numba.njit(cache=True)
def _pop(keys, nodes, pos, size):
    """Remove and return the node with the smallest key; returns (node, new size)."""
    top = nodes[0]
    pos[top] = -2  # closed
    size -= 1
    if size == 0:
        return top, 0
    key = keys[size]
    node = nodes[size]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        if child + 1 < size and keys[child + 1] < keys[child]:
            child += 1
        if key <= keys[child]:
            break
        keys[i] = keys[child]
        nodes[i] = nodes[child]
        pos[nodes[i]] = i
        i = child
    keys[i] = key
    nodes[i] = node
    pos[node] = i
    return top, size


@numba.njit(cache=True)
def astar_grid(free, cost, start, goal, resolution, h_scale):
    """Optimal 8-connected grid path without corner cutting.

    Parameters
    ----------
    free : (ny, nx) bool
    cost : (ny, nx) float64, cost multiplier of entering a cell (>= h_scale > 0)
    start, goal : (2,) int64 cells [iy, ix]
    resolution : cell size in m
    h_scale : lower bound of ``cost`` over free cells (heuristic scale)

    Returns
    -------
    cells : (K, 2) int64 path from start to goal ([0, 2] when unreachable)
    path_cost : float, sum of step length x entered-cell cost (inf when unreachable)
    expanded : int, number of expanded cells
    """
    ny, nx = free.shape
    n = ny * nx
    g = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    # pos[c]: heap slot of an open cell, -1 never opened, -2 closed (indexed heap, decrease-key)
    pos = np.full(n, -1, dtype=np.int64)
    keys = np.empty(n)
    nodes = np.empty(n, dtype=np.int64)
    s = start[0] * nx + start[1]
    t = goal[0] * nx + goal[1]
    gy, gx = goal[0], goal[1]
    h_unit = h_scale * resolution
    g[s] = 0.0
    keys[0] = 0.0
    nodes[0] = s
    pos[s] = 0
    size = 1
    expanded = 0
    while size > 0:
        node, size = _pop(keys, nodes, pos, size)
        expanded += 1
        if node == t:
            break
        y = node // nx
        x = node - y * nx
        g_node = g[node]
        for k in range(8):
            ty = y + _DY[k]
            tx = x + _DX[k]
            if ty < 0 or ty >= ny or tx < 0 or tx >= nx:
                continue
            m = ty * nx + tx
            if pos[m] == -2 or not free[ty, tx]:
                continue
            diagonal = k >= 4
            if diagonal and not (free[y, tx] and free[ty, x]):
                continue
            ng = g_node + resolution * (_SQRT2 if diagonal else 1.0) * cost[ty, tx]
            if ng < g[m]:
                g[m] = ng
                parent[m] = node
                ay = abs(gy - ty)
                ax = abs(gx - tx)
                f = ng + h_unit * octile(ay, ax)
                i = pos[m]
                if i < 0:
                    i = size
                    size += 1
                keys[i] = f
                nodes[i] = m
                _sift_up(keys, nodes, pos, i)
    if pos[t] != -2:
        return np.zeros((0, 2), dtype=np.int64), np.inf, expanded
    length = 1
    node = t
    while node != s:
        node = parent[node]
        length += 1
    cells = np.empty((length, 2), dtype=np.int64)
    node = t
    for i in range(length - 1, -1, -1):
        cells[i, 0] = node // nx
        cells[i, 1] = node - (node // nx) * nx
        node = parent[node]
    return cells, g[t], expanded


def grid_search(free: np.ndarray, cost: np.ndarray, start: np.ndarray, goal: np.ndarray, resolution: float,
                h_scale: float) -> tuple[np.ndarray, float, int]:
    """:func:`astar_grid`'s answer (same arguments and returns): jump point search when every free
    cell costs ``h_scale`` (the path then costs its length times that), A* otherwise."""
    if np.all(cost[free] == h_scale):
        cells, length, expanded = jump_point_grid(free, np.asarray(start, dtype=np.int64),
                                                  np.asarray(goal, dtype=np.int64), resolution)
        return cells, length * h_scale, expanded
    return astar_grid(free, cost, start, goal, resolution, h_scale)


def check_endpoint(name: str, point: np.ndarray, maps: PlanningMaps, snap: bool) -> tuple[np.ndarray, bool]:
    """Cell of a start/goal point; snap to the nearest free cell or raise when it is blocked."""
    grid = maps.grid
    if point.shape != (2,) or not np.all(np.isfinite(point)) or not grid.inside(point):
        raise PlanningInputError(f"{name} {point.tolist()} is outside the room (0..{grid.extent.tolist()} m)")
    cell = grid.cell_of(point)
    if not maps.inflated[tuple(cell)]:
        return cell, False
    if not snap:
        raise PlanningInputError(
            f"{name} {point.tolist()} lies inside an inflated obstacle (robot radius {maps.room.robot_radius} m)"
        )
    free_cells = np.argwhere(~maps.inflated)
    if len(free_cells) == 0:
        raise PlanningInputError(f"{name}: the room has no free cell to snap to")
    nearest = free_cells[np.argmin(np.linalg.norm(grid.centre_of(free_cells) - point, axis=1))]
    return nearest, True


@dataclass
class AStarPlanner:
    """Grid A* (``gas_weight = 0``) or gas-guided A* (``gas_weight = 2``) with shortcutting.

    Parameters
    ----------
    name
        Reported planner name.
    gas_weight
        w_g in the cost; the paper uses 0 and 2.
    clearance_weight, clearance_distance
        0.5 and 0.60 m in the paper.
    shortcut
        Greedy line-of-sight shortcutting after search.
    line_of_sight
        ``continuous`` (supercover checker) or ``grid`` (half-cell sampling, the paper's deployed
        test). A shortcut path the continuous checker rejects falls back to the grid path.
    snap
        Snap a start/goal inside an inflated obstacle to the nearest free cell (reported in
        ``info``) instead of raising :class:`PlanningInputError`.
    """

    name: str = "astar"
    gas_weight: float = 0.0
    clearance_weight: float = 0.5
    clearance_distance: float = 0.60
    shortcut: bool = True
    line_of_sight: str = "continuous"
    snap: bool = False

    @staticmethod
    def warm_up() -> None:
        """Load or compile the numba core so that the first timed plan measures search only."""
        free = np.ones((3, 3), dtype=np.bool_)
        astar_grid(free, np.ones((3, 3)), np.array([0, 0]), np.array([2, 2]), 1.0, 1.0)
        jump_point_grid(free, np.array([0, 0]), np.array([2, 2]), 1.0)
        shortcut_path(~free, 1.0, np.array([[0.5, 0.5], [1.5, 1.5], [2.5, 2.5]]))

    def cost_map(self, maps: PlanningMaps, concentration: np.ndarray | None) -> np.ndarray:
        return cell_cost(maps.clearance, concentration, self.gas_weight, self.clearance_weight,
                         self.clearance_distance)

    def plan(self, maps: PlanningMaps, start, goal, concentration: np.ndarray | None = None,
             cost: np.ndarray | None = None) -> PlanResult:
        """Plan from ``start`` to ``goal`` ([x, y] in m) on ``maps``.

        ``concentration`` is the normalised C field (ny, nx) in [0, 1]; ``cost`` may pass a
        precomputed :meth:`cost_map` to keep map preparation out of repeated calls.
        """
        start = np.asarray(start, dtype=float)
        goal = np.asarray(goal, dtype=float)
        s_cell, s_snapped = check_endpoint("start", start, maps, self.snap)
        g_cell, g_snapped = check_endpoint("goal", goal, maps, self.snap)
        if cost is None:
            cost = self.cost_map(maps, concentration)
        free = ~maps.inflated
        h_scale = float(cost[free].min())
        grid = maps.grid
        r = grid.resolution
        t0 = time.perf_counter()
        cells, path_cost, expanded = grid_search(free, cost, s_cell, g_cell, r, h_scale)
        if len(cells) == 0:
            runtime = (time.perf_counter() - t0) * 1e3
            return PlanResult(self.name, False, f"goal {goal.tolist()} is unreachable from start {start.tolist()}",
                              np.zeros((0, 2)), None, runtime, {"expanded": int(expanded)})
        first = start if not s_snapped else grid.centre_of(s_cell)
        last = goal if not g_snapped else grid.centre_of(g_cell)
        centres = grid.centre_of(cells)
        # the route starts and ends at the requested points; their cell centres follow/precede them
        lead = [first[None]] if (first != centres[0]).any() else []
        tail = [last[None]] if (last != centres[-1]).any() else []
        grid_path = np.concatenate(lead + [centres] + tail)
        path = shortcut_path(maps.inflated, r, grid_path, self.line_of_sight) if self.shortcut else grid_path
        runtime = (time.perf_counter() - t0) * 1e3
        rejected = self.shortcut and not path_valid(maps.inflated, r, path)
        if rejected:
            path = grid_path
        metrics = PathEvaluator(maps, concentration)(path)
        info = {"path_cost": float(path_cost), "expanded": int(expanded), "grid_waypoints": len(grid_path),
                "shortcut_rejected": bool(rejected), "start_snapped": s_snapped, "goal_snapped": g_snapped}
        return PlanResult(self.name, True, "ok", path, metrics, runtime, info)
