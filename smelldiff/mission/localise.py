"""Where each zone's leak is: source-term estimation on the zone's readings (or the smoothed peak).

The forward model's candidates are the free cells within ``search_radius`` of any zone of the gas
(a leak is always near what the sweep smelled: the lanes pass within half a lane spacing of it,
and the plume is strongest there). A gas with one zone uses every reading of the sweep. With
several zones (several leaks, or one plume the threshold split), each zone's inference reads the
cells within ``search_radius`` of that zone only, with its candidates there too, so that a second
plume is not mistaken for the first one's model error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.mapping.estimators import SourceEstimate, smoothed_peak
from smelldiff.mapping.source_term import (
    SourcePosterior,
    SourceReceptorModel,
    SourceTermConfig,
    infer_source,
    source_receptor_model,
)
from smelldiff.mapping.zones import Zone
from smelldiff.sensing.sweep_map import SweepMap

ESTIMATORS = ("source_term", "smoothed_peak")


@dataclass(frozen=True)
class LocaliseConfig:
    """How each zone's source is estimated (conf/mission/ holds the deployed settings)."""

    estimator: str = "source_term"  # source_term | smoothed_peak
    search_radius: float = 1.5  # m around the zones: candidate sources (and, with several zones, readings)

    def __post_init__(self):
        if self.estimator not in ESTIMATORS:
            raise ValueError(f"unknown source estimator {self.estimator!r}; choose one of {list(ESTIMATORS)}")
        if not self.search_radius > 0:
            raise ValueError(f"search_radius must be > 0 m, got {self.search_radius}")


def near(cells: np.ndarray, shape: tuple[int, int], radius_cells: float) -> np.ndarray:
    """(ny, nx) bool: the cells within ``radius_cells`` of any of ``cells`` (K, 2) [iy, ix]."""
    mask = np.zeros(shape, dtype=bool)
    mask[tuple(np.asarray(cells).T)] = True
    return ndimage.distance_transform_edt(~mask) <= radius_cells


def zone_region(zones: list[Zone], grid, config: LocaliseConfig) -> np.ndarray:
    """(ny, nx) bool: the room cells within ``search_radius`` of any of ``zones``."""
    return near(np.concatenate([z.cells for z in zones]), grid.shape, config.search_radius / grid.resolution)


def zone_model(domain: DispersionDomain, gas: str, zones: list[Zone], filament: FilamentConfig,
               term: SourceTermConfig, config: LocaliseConfig, region: np.ndarray | None = None
               ) -> SourceReceptorModel:
    """The forward model of ``gas`` with candidates near its zones, or in ``region`` (cached by it)."""
    if region is None:
        region = zone_region(zones, domain.grid.planar(), config)
    return source_receptor_model(domain, gas, filament, term, region)


def locate_zones(sweep: SweepMap, zones: list[Zone], smooth: np.ndarray, config: LocaliseConfig,
                 model: SourceReceptorModel | None = None, term: SourceTermConfig = SourceTermConfig()
                 ) -> list[tuple[SourceEstimate, SourcePosterior | None]]:
    """One estimate per zone (and its posterior with ``source_term``; ``model`` from :func:`zone_model`)."""
    if config.estimator == "smoothed_peak":
        return [(smoothed_peak(z, smooth), None) for z in zones]
    out = []
    for z in zones:
        view, candidates = sweep, None
        if len(zones) > 1:
            own = near(z.cells, sweep.grid.shape, config.search_radius / sweep.grid.resolution)
            view = SweepMap(sweep.gas, sweep.grid, np.where(own, sweep.mean, 0.0), np.where(own, sweep.count, 0),
                            sweep.units, sweep.meta)
            candidates = own
        post = infer_source(view, model, term, candidates)
        est = SourceEstimate(sweep.gas, "source_term", post.mode.copy(), z.index, {"posterior": post.summary()})
        out.append((est, post))
    return out
