"""Execution speed: wall time of simulated runs of the MuJoCo base, one thread. Target: a 60 s run
(the follower's timeout) in <= 10 s wall. Runs: an A* route across the arena (reached before the
timeout), and a route into a wall that keeps the base pushing for the full 60 s (contacts every
step, the slowest case); each against its simulated time, so the real-time factor is read in the
same run."""

from __future__ import annotations

import numpy as np

from benchmarks.common import write
from smelldiff.eval.tables import markdown_table
from smelldiff.execution import FollowerConfig, arena_model, execute_route
from smelldiff.planning.astar import AStarPlanner
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import load_room

REPEATS = 5


def main() -> None:
    room = load_room("arena")
    maps = PlanningMaps(room)
    cfg = FollowerConfig()
    model = arena_model(room, cfg.base, cfg.timestep)
    routes = {"A* across the arena": AStarPlanner().plan(maps, [2.0, 2.0], [20.0, 14.0]).path,
              "into a wall (full 60 s, in contact)": np.array([[2.0, 2.0], [9.0, 2.0]])}
    rows = []
    for name, route in routes.items():
        execute_route(room, route, np.array([2.0, 2.0, 0.0]), cfg, model)  # warm-up
        recs = [execute_route(room, route, np.array([2.0, 2.0, 0.0]), cfg, model) for _ in range(REPEATS)]
        wall = float(np.median([r.wall_s for r in recs]))
        sim = recs[0].time_s
        rows.append({"run": name, "status": recs[0].status, "simulated (s)": round(sim, 2),
                     "wall (s, median)": round(wall, 3), "real-time factor": round(sim / wall, 1),
                     "wall for 60 s simulated (s)": round(60.0 * wall / sim, 3)})
    text = ("# Execution benchmark (MuJoCo, CPU, physics 200 Hz, control 50 Hz)\n\n"
            f"Medians of {REPEATS} runs after a warm-up. Target: a 60 s run in <= 10 s wall.\n\n"
            + markdown_table(rows, list(rows[0])))
    write("execution", rows, text)


if __name__ == "__main__":
    main()
