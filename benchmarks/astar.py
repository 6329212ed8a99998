"""A* and gas-guided A*: ours (numba) vs pyastar2d (C++) on the same grids, in the same run.

pyastar2d allows corner cuts and charges a diagonal move like a straight one, so besides time
we re-price its paths under the paper's cost and count corner cuts and invalid segments.
Map preparation (cost maps) is outside the timer, as in the paper; our time covers search
(``search``) and search plus shortcutting (``plan``). The concentration field is an analytic
Gaussian plume (source and wind below), a stand-in until fields from the dispersion module are
benchmarked.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pyastar2d

from benchmarks.common import free_pairs, time_ms, write
from smelldiff.planning.astar import AStarPlanner, astar_grid
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import load_room
from smelldiff.world.segments import path_valid

WORLDS = {"planning_map": (2.5, 4.5), "arena": (3.0, 8.0)}  # world: plume source (x, y) in m
REPEATS = 30
N_PAIRS = 12


def gaussian_plume(maps: PlanningMaps, source, wind=(1.0, 0.0), spread=0.15) -> np.ndarray:
    """Normalised analytic plume: crosswind sigma grows as ``spread`` x downwind distance."""
    xy = maps.grid.cell_centres()
    d = xy - np.asarray(source)
    w = np.asarray(wind) / np.linalg.norm(wind)
    down = d @ w
    cross = d @ np.array([-w[1], w[0]])
    sigma = 0.2 + spread * np.maximum(down, 0.0)
    c = np.where(down > -0.3, np.exp(-0.5 * (cross / sigma) ** 2) / (1 + 0.2 * np.maximum(down, 0)), 0.0)
    c[maps.occupancy] = 0.0
    return c / c.max()


def price(cells: np.ndarray, cost: np.ndarray, r: float) -> float:
    """Paper cost of a cell path: step length x entered-cell cost."""
    steps = np.diff(cells, axis=0)
    return float((r * np.hypot(steps[:, 0], steps[:, 1]) * cost[cells[1:, 0], cells[1:, 1]]).sum())


def corner_cuts(cells: np.ndarray, free: np.ndarray) -> int:
    steps = np.diff(cells, axis=0)
    diag = (steps[:, 0] != 0) & (steps[:, 1] != 0)
    a, d = cells[:-1][diag], steps[diag]
    return int((~(free[a[:, 0] + d[:, 0], a[:, 1]] & free[a[:, 0], a[:, 1] + d[:, 1]])).sum())


def main() -> None:
    rows = []
    AStarPlanner.warm_up()
    for world, source in WORLDS.items():
        maps = PlanningMaps(load_room(world))
        r = maps.grid.resolution
        free = ~maps.inflated
        conc = gaussian_plume(maps, source)
        for variant, gas_weight in (("astar", 0.0), ("gas_astar", 2.0)):
            planner = AStarPlanner(name=variant, gas_weight=gas_weight)
            cost = planner.cost_map(maps, conc)
            h_scale = float(cost[free].min())
            weights = np.where(free, cost, np.inf).astype(np.float32)
            for i, (a, b) in enumerate(free_pairs(maps, N_PAIRS)):
                s, g = maps.grid.cell_of(a), maps.grid.cell_of(b)
                search = partial(astar_grid, free, cost, s, g, r, h_scale)
                _, our_cost, _ = search()
                peer_search = partial(pyastar2d.astar_path, weights, tuple(s), tuple(g), allow_diagonal=True)
                peer = peer_search()
                # interleaved so that machine drift hits all three alike; the planner's own timer
                # covers search, grid path and shortcutting
                t_search, t_plan, t_peer = np.median([
                    (time_ms(search), planner.plan(maps, a, b, conc, cost=cost).runtime_ms, time_ms(peer_search))
                    for _ in range(REPEATS)], axis=0)
                rows.append({
                    "world": world, "planner": variant, "pair": i, "ours_search_ms": t_search,
                    "ours_plan_ms": t_plan, "pyastar2d_ms": t_peer, "ours_cost": float(our_cost),
                    "pyastar2d_cost": price(peer, cost, r),
                    "pyastar2d_corner_cuts": corner_cuts(peer, free),
                    "pyastar2d_valid": path_valid(maps.inflated, r, maps.grid.centre_of(peer)),
                })
    lines = ["# A* benchmark: ours (numba) vs pyastar2d (C++), same grids, same run", "",
             f"{N_PAIRS} start-goal pairs >= 3 m apart (seed 0) per world; median of {REPEATS} interleaved "
             "calls per pair, mean over pairs.", "",
             "| world | planner | ours search (ms) | ours search+shortcut (ms) | pyastar2d (ms) | "
             "ours search+shortcut / pyastar2d | paper cost ours | paper cost pyastar2d | pyastar2d corner cuts | "
             "pyastar2d invalid paths |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for world in WORLDS:
        for variant in ("astar", "gas_astar"):
            sel = [x for x in rows if x["world"] == world and x["planner"] == variant]
            m = {k: float(np.mean([x[k] for x in sel])) for k in sel[0] if isinstance(sel[0][k], float)}
            lines.append(
                f"| {world} | {variant} | {m['ours_search_ms']:.3f} | {m['ours_plan_ms']:.3f} | "
                f"{m['pyastar2d_ms']:.3f} | {m['ours_plan_ms'] / m['pyastar2d_ms']:.2f} | {m['ours_cost']:.3f} | "
                f"{m['pyastar2d_cost']:.3f} | {sum(x['pyastar2d_corner_cuts'] for x in sel)} | "
                f"{sum(not x['pyastar2d_valid'] for x in sel)}/{len(sel)} |")
    lines += ["", "Paper (Table 'Controlled planner comparison'): A* 15.2 ms, gas A* 72.3 ms on the 10 m x 6 m map."]
    write("astar", rows, "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
