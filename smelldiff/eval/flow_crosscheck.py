"""Suite ``flow_crosscheck``: the built-in solver against OpenFOAM on the same room and inlets.

Per inlet speed: relative L2 difference of the velocity over the fluid cells, the recirculation
zone behind the (first) obstacle and the stagnation region in front of it for both backends,
and a side-by-side figure.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from smelldiff.eval.flow_figures import plot_flows
from smelldiff.eval.tables import write_table
from smelldiff.flow.backends import BuiltinFlow, OpenFOAMFlow
from smelldiff.flow.wake import wake_metrics
from smelldiff.world.room import load_room


def relative_l2(a: np.ndarray, b: np.ndarray, mask: np.ndarray) -> float:
    """||a - b|| / ||b|| over the cells of ``mask``."""
    return float(np.linalg.norm((a - b)[mask]) / np.linalg.norm(b[mask]))


@dataclass
class FlowCrossCheckSuite:
    world: str
    speeds: list[float]
    builtin: dict
    openfoam: dict

    def run(self, out_dir: str | Path) -> dict:
        out_dir = Path(out_dir)
        room = load_room(self.world)
        if not room.obstacles:
            raise ValueError(f"world {self.world!r} has no obstacle to measure a wake behind")
        rows = []
        for speed in self.speeds:
            flows = {"builtin": BuiltinFlow(speed=speed, **self.builtin).solve(room),
                     "openfoam": OpenFOAMFlow(speed=speed, **self.openfoam).solve(room)}
            diff = relative_l2(flows["builtin"].velocity, flows["openfoam"].velocity, flows["openfoam"].fluid)
            for backend, flow in flows.items():
                rows.append({"speed (m/s)": speed, "backend": backend, "rel. L2 vs OpenFOAM": diff,
                             **{k.replace("_", " "): v for k, v in
                                wake_metrics(flow, room.obstacles[0], speed).items()}})
            plot_flows([(f"{name}, inlet {speed} m/s", f) for name, f in flows.items()], room,
                       out_dir / f"flows_{speed:g}.png")
        columns = list(rows[0])
        write_table(out_dir, rows, columns,
                    f"Built-in solver vs OpenFOAM (simpleFoam, k-epsilon) in {room.name}: recirculation behind "
                    "and stagnation in front of the obstacle along its centre line (m, m/s).", "tab:flow_crosscheck")
        return {"rows": rows}
