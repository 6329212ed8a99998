"""The paper's scene graph: one sweep of the room, one zone set per gas, and each zone's source
placed at its smoothed sweep peak (no source-term estimation, no second look). The language suite's
paper table and notebook 02 build their graphs with it; the deployed mission is
:class:`smelldiff.mission.mission.Mission`."""

from __future__ import annotations

import numpy as np

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.flow.backends import BuiltinFlow
from smelldiff.graph.olfactory_graph import OlfactoryGraph
from smelldiff.mapping.estimators import smoothed_peak
from smelldiff.mapping.zones import ZoneConfig, extract_zones
from smelldiff.sensing.sweep import SweepConfig, run_sweep
from smelldiff.world.coverage import serpentine_path
from smelldiff.world.room import load_room


def peak_scene_graph(world: str, speed: float, sources: dict, encoder, seed: int, sweep: dict | None = None,
                     filament: FilamentConfig | None = None, zones: dict | None = None, lane_spacing: float = 0.5,
                     flow=None) -> OlfactoryGraph:
    """Sweep ``world`` with one leak per gas (``sources``: {gas: [x, y, z] m}) and build its graph.

    ``flow``: a flow backend (``conf/flow/``); by default the built-in solver at inlet ``speed``
    (m/s). ``sweep``, ``zones``: SweepConfig and ZoneConfig settings; ``filament``: the model's
    settings (None: the defaults);
    ``lane_spacing``: the serpentine's lane spacing (m); ``seed``: the sweep's seed."""
    room = load_room(world)
    domain = DispersionDomain.build(room, (flow or BuiltinFlow(speed=speed)).solve(room))
    path = serpentine_path(room, lane_spacing=lane_spacing)
    maps, _ = run_sweep(domain, {g: np.asarray(p, dtype=float)[None] for g, p in sources.items()}, path,
                        SweepConfig(**(sweep or {})), filament or FilamentConfig(), seed)
    zcfg = ZoneConfig(**(zones or {}))
    found, estimates = {}, {}
    for gas, m in maps.items():
        zs, smooth = extract_zones(m, zcfg)
        found[gas] = zs
        if zs:
            estimates[gas] = [smoothed_peak(zs[0], smooth)]
    provenance = {"world": world, "inlet_speed": speed, "sources": sources, "seed": seed, "sweep": sweep or {}}
    return OlfactoryGraph.build(room, found, estimates, encoder, provenance)
