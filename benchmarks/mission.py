"""The mission's speed: one mission from the sweep to the robot's arrival, with the room's flow
cached. Targets: <= 60 s for the whole mission on 2 cores, <= 10 s for the source inference
(zones, forward model from the room's flow, posterior per zone, the second look's inference
included). The text encoder is loaded once before the runs (a deployed robot keeps it loaded)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from benchmarks.common import write
from smelldiff.config_files import build_entry
from smelldiff.eval.tables import markdown_table
from smelldiff.world.room import load_room

REPEATS = 2
CASES = {  # name: (mission overrides, leaks, request)
    "reference room, 3 leaks, 0.5 m/s": (
        ["world=reference_room", "flow.speed=0.5"],
        [{"gas": "chlorine", "position": [2.0, 4.8, 0.5]}, {"gas": "methane", "position": [7.0, 1.2, 0.5]},
         {"gas": "carbon_monoxide", "position": [2.3, 3.1, 0.5]}], "the swimming-pool smell"),
    "arena, 3 leaks, 0.5 m/s": (
        ["world=arena", "flow=potential", "flow.speed=0.5", "sweep.speed=1.0", "filament.obstacle_mode=slide",
         "source_term.lid=1.2"],
        [{"gas": "chlorine", "position": [19.5, 10.0, 0.5]}, {"gas": "ethanol", "position": [14.0, 14.0, 0.5]},
         {"gas": "methane", "position": [21.0, 6.0, 0.2]}], "the alcohol smell"),
}


def main() -> None:
    rows = []
    for name, (overrides, leaks, request) in CASES.items():
        mission = build_entry("mission", "default", overrides)
        mission.grounder()  # the encoder, loaded once
        mission.flow.solve(load_room(mission.world))  # cached before the timed runs
        runs = [replace(mission, seed=seed).run(leaks, request, execute=True) for seed in range(REPEATS)]
        times = {k: float(np.median([r.times.get(k, 0.0) for r in runs])) for k in runs[0].times}
        total = float(np.median([sum(r.times.values()) for r in runs]))
        truth = runs[0].truth()
        rows.append({"mission": name, "total (s)": round(total, 1), "inference (s)": round(times["inference"], 1),
                     **{f"{k} (s)": round(v, 2) for k, v in times.items() if k != "inference"},
                     "looked twice": sum(r.looked for r in runs),
                     "arrival (m)": round(float(np.median([np.linalg.norm(r.execution.final_pose[:2] - r.truth())
                                                           for r in runs if r.execution is not None])), 3)
                     if truth is not None else None})
    text = ("# Mission benchmark (one process; the room's flow cached, the encoder loaded)\n\n"
            f"Medians of {REPEATS} missions (seeds 0..{REPEATS - 1}). Targets: a mission <= 60 s, its source "
            "inference <= 10 s.\n\n" + markdown_table(rows, list(dict.fromkeys(k for r in rows for k in r))))
    write("mission", rows, text, threads=2)


if __name__ == "__main__":
    main()
