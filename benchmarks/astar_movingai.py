"""A* on the MovingAI benchmark (../shared/external/movingai): optimal answers and total time per
map, ours (numba) against pyastar2d (C++) and tcod's A* (libtcod, C), over the same scenarios in
one run. "ours" is what the planner runs on a uniform-cost map (jump point search,
:class:`~smelldiff.planning.jump_point.JumpPointGrid`, each map prepared once as pyastar2d's
weights are); "ours A*" is the plain A* it runs on the planner's non-uniform costs, beside it.

Each map's scenarios are spread over its buckets (``PER_MAP`` of them). An answer is optimal when
its octile length (straight 1, diagonal sqrt 2) equals the listed optimal length within 1e-6.
pyastar2d and tcod may cut corners and pyastar2d charges a diagonal like a straight move, so their
answers need not be optimal under the benchmark's rule; their times are beside ours anyway. A
planner's time on a map is the sum over the scenarios of one search each, after one warm-up search
per planner and map, the least of ``PASSES`` such passes (the machine's noise only adds time).
Preparing the map (ours: the padded grid, its stop flags and work records; pyastar2d: its weights;
tcod: its map) is timed once and reported beside, not in the total.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from benchmarks.common import write
from smelldiff.eval.tables import markdown_table
from smelldiff.planning.astar import astar_grid
from smelldiff.planning.jump_point import JumpPointGrid
from smelldiff.planning.movingai import octile_length, read_map, read_scenarios, spread

DATA = Path(__file__).resolve().parents[2] / "shared" / "external" / "movingai"
PER_MAP = 40
PASSES = 5


def _ours(free: np.ndarray):
    prepared = JumpPointGrid(free)  # the map prepared once, as pyastar2d's weights below

    def search(start, goal):
        return prepared.search(start[::-1], goal[::-1], 1.0)[0]

    return search


def _ours_astar(free: np.ndarray):
    cost = np.ones(free.shape)

    def search(start, goal):
        return astar_grid(free, cost, np.array(start[::-1]), np.array(goal[::-1]), 1.0, 1.0)[0]

    return search


def _pyastar2d(free: np.ndarray):
    import pyastar2d

    weights = np.where(free, 1.0, np.inf).astype(np.float32)

    def search(start, goal):
        path = pyastar2d.astar_path(weights, start[::-1], goal[::-1], allow_diagonal=True)
        return np.zeros((0, 2), dtype=np.int64) if path is None else np.asarray(path)

    return search


def _tcod(free: np.ndarray):
    import tcod

    astar = tcod.path.AStar(free.T.astype(np.int8), diagonal=float(np.sqrt(2.0)))  # tcod indexes [x, y]

    def search(start, goal):
        path = astar.get_path(start[0], start[1], goal[0], goal[1])
        return np.asarray([(y, x) for x, y in [start, *path]], dtype=np.int64).reshape(-1, 2)

    return search


PLANNERS = {"ours": _ours, "ours A*": _ours_astar, "pyastar2d": _pyastar2d, "tcod": _tcod}


def main() -> None:
    if not DATA.is_dir():
        raise SystemExit(f"the MovingAI data is not at {DATA} (../shared/external/movingai)")
    rows = []
    for map_path in sorted(DATA.glob("*.map")):
        free = read_map(map_path)
        scenarios = spread(read_scenarios(map_path.with_name(map_path.name + ".scen")), PER_MAP)
        row = {"map": map_path.stem, "size": f"{free.shape[1]} x {free.shape[0]}", "scenarios": len(scenarios)}
        for name, make in PLANNERS.items():
            try:
                t0 = time.perf_counter()
                search = make(free)
                prepare = time.perf_counter() - t0
            except ImportError as err:
                row |= {f"{name} optimal": f"not installed ({err.name})", f"{name} total (ms)": None}
                continue
            search(scenarios[0].start, scenarios[0].goal)  # warm-up (numba compiles on first use)
            optimal, total = 0, np.inf
            for k in range(PASSES):
                elapsed = 0.0
                for s in scenarios:
                    t0 = time.perf_counter()
                    cells = search(s.start, s.goal)
                    elapsed += time.perf_counter() - t0
                    if k == 0:
                        optimal += len(cells) > 0 and abs(octile_length(cells) - s.optimal) < 1e-6
                total = min(total, elapsed)
            row |= {f"{name} optimal": f"{optimal}/{len(scenarios)}", f"{name} total (ms)": round(total * 1e3, 1),
                    f"{name} prepare (ms)": round(prepare * 1e3, 1)}
        if row.get("pyastar2d total (ms)"):
            row["ours / pyastar2d time"] = round(row["ours total (ms)"] / row["pyastar2d total (ms)"], 2)
        rows.append(row)
    columns = list(dict.fromkeys(k for r in rows for k in r))
    text = ("# A* on the MovingAI benchmark: ours vs pyastar2d and tcod, same scenarios, same run\n\n"
            f"{PER_MAP} scenarios per map spread over its buckets; optimal = the listed octile length without corner "
            "cutting (within 1e-6); total = the sum of one search per scenario (one thread), the least of "
            f"{PASSES} passes; prepare = building the planner's map once, not in the total. ours: jump point "
            "search (what the planner runs where every cell costs the same); ours A*: without the pruning (what it "
            "runs on its clearance and gas costs).\n\n"
            + markdown_table(rows, columns))
    write("astar_movingai", rows, text)


if __name__ == "__main__":
    main()
