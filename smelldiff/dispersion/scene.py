"""The concentration plane of one gas from its sources (a multi-gas scene is one plane per gas).

``time_averaged_plane`` runs the filament model and averages the concentration on a horizontal
plane after a spin-up; ``mean_field_plane`` is the fast steady alternative. Results are
:class:`~smelldiff.world.fields.GridField` planes in ppm, cached on disk by a hash of (room,
flow, gas, sources, model config, seed).
"""

from __future__ import annotations

import zlib
from dataclasses import asdict, dataclass

import numpy as np

from smelldiff.cache import cached, config_key
from smelldiff.dispersion.concentration import CUTOFF, concentration_plane, obstacle_sums
from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig, FilamentSimulation
from smelldiff.dispersion.gases import get_gas
from smelldiff.dispersion.mean_field import (
    MeanFieldSolver,
    matched_diffusivity,
    representative_drift,
    source_strength,
)
from smelldiff.world.fields import GridField, load_field

CACHE_VERSION = 1


@dataclass(frozen=True)
class AveragingConfig:
    """Time averaging of the filament model: total simulated time, spin-up, sampling period (s)
    and the height of the averaged plane (m)."""

    duration: float = 300.0
    spin_up: float = 60.0
    sample_every: float = 1.0
    z: float = 0.5


def gas_seed(seed: int, gas: str) -> np.random.Generator:
    """Independent, reproducible random stream per (seed, gas)."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), zlib.crc32(gas.encode())]))


def time_averaged_plane(domain: DispersionDomain, gas: str, sources, config: FilamentConfig = FilamentConfig(),
                        averaging: AveragingConfig = AveragingConfig(), seed: int = 0,
                        cache: bool = True) -> GridField:
    """Mean ppm over the plane z = ``averaging.z`` (room 2-D grid) after the spin-up."""
    g = get_gas(gas)
    sources = np.atleast_2d(np.asarray(sources, dtype=float))
    if not 0 <= averaging.spin_up < averaging.duration:
        raise ValueError(f"spin_up {averaging.spin_up} s must lie in [0, duration {averaging.duration} s)")
    settings = {"model": "filament", "gas": gas, "sources": sources.tolist(), "config": asdict(config),
                "averaging": asdict(averaging), "seed": seed, "cutoff": CUTOFF, "version": CACHE_VERSION}

    def compute() -> GridField:
        sim = FilamentSimulation(domain, sources, g.specific_gravity, config, gas_seed(seed, gas),
                                 averaging.duration)
        sim.run(averaging.spin_up)
        plane = np.zeros(domain.grid.planar().shape)
        sums = obstacle_sums(domain.kind)
        n_samples = int(round((averaging.duration - averaging.spin_up) / averaging.sample_every))
        for _ in range(n_samples):
            sim.run(averaging.sample_every)
            concentration_plane(averaging.z, plane.shape, sim.live(), domain.kind, domain.grid.resolution, out=plane,
                                sums=sums)
        meta = {**settings, "room": domain.room.name, "filaments_released": int(sim.n),
                "filament_steps": int(sim.filament_steps)}
        return GridField(plane / max(n_samples, 1), domain.grid.planar(), "concentration", "ppm", meta)

    return cached("dispersion", config_key(domain.content_hash(), settings), compute, load_field, cache)


def mean_field_plane(domain: DispersionDomain, gas: str, sources, config: FilamentConfig = FilamentConfig(),
                     z: float = 0.5, coarsen: int = 2, drift_age: float = 30.0,
                     solver: MeanFieldSolver | None = None) -> tuple[GridField, MeanFieldSolver]:
    """Steady mean-field ppm on the plane z; pass the returned solver back in for further sources."""
    g = get_gas(gas)
    if solver is None:
        solver = MeanFieldSolver.for_domain(domain, matched_diffusivity(config),
                                            representative_drift(config, g.specific_gravity, drift_age), coarsen)
    c = solver.solve(sources, source_strength(config))
    meta = {"model": "mean_field", "gas": gas, "sources": np.atleast_2d(sources).tolist(), "coarsen": coarsen,
            "drift_age": drift_age, "K": matched_diffusivity(config)}
    return GridField(solver.plane(c, z), domain.grid.planar(), "concentration", "ppm", meta), solver
