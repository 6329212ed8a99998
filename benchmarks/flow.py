"""Steady flow of reference_room (2-D, 0.1 m, inlet 1.0 m/s): built-in solver vs OpenFOAM
(simpleFoam k-epsilon, one core) side by side in the same run, caches off. Target: built-in <= 30 s."""

from __future__ import annotations

import shutil
import time

import numpy as np

from benchmarks.common import write
from smelldiff.flow.backends import BuiltinFlow, OpenFOAMFlow
from smelldiff.world.room import load_room

REPEATS = 3


def main() -> None:
    room = load_room("reference_room")
    backends = {"builtin": BuiltinFlow(speed=1.0, cache=False)}
    if shutil.which("simpleFoam"):
        backends["openfoam"] = OpenFOAMFlow(speed=1.0, cache=False)
    rows = []
    for name, backend in backends.items():
        times = []
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            flow = backend.solve(room)
            times.append(time.perf_counter() - t0)
        steps = len(flow.meta.get("residuals", [])) or flow.meta.get("iterations")
        rows.append({"backend": name, "median_s": float(np.median(times)), "min_s": float(np.min(times)),
                     "iterations": steps})
    lines = ["# Flow benchmark: reference_room, 2-D at 0.1 m (100 x 60 cells), inlet 1.0 m/s", "",
             f"Median of {REPEATS} solves, caches off; built-in = Newton steps, OpenFOAM = SIMPLE iterations.", "",
             "| backend | median (s) | min (s) | iterations |", "|---|---|---|---|"]
    lines += [f"| {r['backend']} | {r['median_s']:.2f} | {r['min_s']:.2f} | {r['iterations']} |" for r in rows]
    if len(rows) == 2:
        lines += ["", f"built-in / OpenFOAM time: {rows[0]['median_s'] / rows[1]['median_s']:.2f}"]
    lines += ["", "Target: built-in <= 30 s on 2 cores."]
    write("flow", rows, "\n".join(lines) + "\n",
          threads="the built-in solver on the libraries' default threads and OpenFOAM on one process")


if __name__ == "__main__":
    main()
