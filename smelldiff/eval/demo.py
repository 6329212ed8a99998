"""The embedded default end to end (``smelldiff demo``): writes a report folder."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.dispersion.gases import gas_catalogue
from smelldiff.dispersion.scene import AveragingConfig, time_averaged_plane
from smelldiff.eval.dispersion_figures import plot_gas_planes
from smelldiff.eval.flow_figures import plot_flows
from smelldiff.eval.world_maps import WorldMapsSuite
from smelldiff.flow.backends import BuiltinFlow
from smelldiff.world.room import load_room

DEMO_INLET_SPEEDS = (0.1, 0.5, 1.0)  # m/s, the paper's inlet settings
DEMO_SOURCE = (2.0, 2.55, 0.5)  # m; one leak position for every gas in the dispersion figure


def run_demo(out_dir: Path) -> Path:
    """Run every stage available and write ``out_dir/index.md`` listing what was produced."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    maps = WorldMapsSuite().run(out_dir / "worlds")
    lines = ["# SmellDiffusion demo report", "", "## Worlds (occupancy, inflation, clearance, sweep)", ""]
    lines += [f"- {name}: [{Path(p).name}]({Path(p).relative_to(out_dir)})" for name, p in maps.items()]
    room = load_room("reference_room")
    flows = [(f"built-in solver, inlet {v} m/s", BuiltinFlow(speed=v).solve(room)) for v in DEMO_INLET_SPEEDS]
    flow_png = plot_flows(flows, room, out_dir / "flow" / "reference_room_flows.png")
    lines += ["", "## Flow (speed and streamlines per inlet setting)", "",
              f"- {room.name}: [{flow_png.name}]({flow_png.relative_to(out_dir)})"]
    domain = DispersionDomain.build(room, flows[1][1])
    planes = {gas: time_averaged_plane(domain, gas, DEMO_SOURCE, FilamentConfig(), AveragingConfig())
              for gas in gas_catalogue()}
    gas_png = plot_gas_planes(planes, {g: np.array(DEMO_SOURCE) for g in planes}, room,
                              out_dir / "dispersion" / "reference_room_gases.png",
                              f"time-averaged filament field, inlet {DEMO_INLET_SPEEDS[1]} m/s, 300 s")
    lines += ["", "## Dispersion (one leak per gas, time-averaged at z = 0.5 m)", "",
              f"- {room.name}: [{gas_png.name}]({gas_png.relative_to(out_dir)})"]
    index = out_dir / "index.md"
    index.write_text("\n".join(lines) + "\n")
    return out_dir
