"""Where each zone's leak is: source-term estimation on the zone's readings (or the smoothed peak).

The forward model's candidates are the free cells within ``search_radius`` of any zone of the gas
(a leak is always near what the sweep smelled: the lanes pass within half a lane spacing of it,
and the plume is strongest there). They are solved in two passes (coarse to fine): first every
``coarse``-th mean-field cell along y and x, then every cell around the room cells where that
pass's posterior puts the most probable ``refine_mass`` of its mass, and the posterior is taken
again. The tempered posterior is broad on the scale of the coarse lattice, so the second pass
sees where the first one found the leak, at a fraction of the back-substitutions; cells outside
keep the first pass's (lower) probabilities. A gas with one zone uses every reading of the sweep. With
several zones (several leaks, or one plume the threshold split), each zone's inference reads the
cells within ``search_radius`` of that zone only, with its candidates there too, so that a second
plume is not mistaken for the first one's model error. Then the whole map decides which zones'
sources are leaks (:mod:`smelldiff.mapping.joint_sources`): a zone whose source the map does not
need, a part of another zone's plume, takes that zone's estimate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.mapping.estimators import SourceEstimate, smoothed_peak
from smelldiff.mapping.joint_sources import explain_zones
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
    threads: int = 2  # forward-model solves and likelihood blocks at once (1 where processes share the cores)
    coarse: int = 2  # the first pass's lattice step in mean-field cells (1: one pass over every cell)
    refine_mass: float = 0.9  # the second pass covers the first's most probable cells holding this mass
    joint: bool = False  # several zones of a gas: keep the sources the whole map needs (joint_sources)
    joint_penalty: float | None = None  # per source, tempered log-likelihood; None: the information criterion

    def __post_init__(self):
        if int(self.coarse) != self.coarse or self.coarse < 1 or not 0 < self.refine_mass <= 1:
            raise ValueError(f"localise needs a whole coarse >= 1 and refine_mass in (0, 1], got {self.coarse!r}, "
                             f"{self.refine_mass!r}")
        if int(self.threads) != self.threads or self.threads < 1:
            raise ValueError(f"localise.threads must be a whole number >= 1, got {self.threads!r}")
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
               term: SourceTermConfig, config: LocaliseConfig, region: np.ndarray | None = None,
               base: SourceReceptorModel | None = None, lattice: int = 1) -> SourceReceptorModel:
    """The forward model of ``gas`` with candidates near its zones, or in ``region`` (every
    ``lattice``-th mean-field cell), computed at mission time (a region is particular to one
    sweep, so it is not cached); ``base``, a model over other candidates, keeps its columns."""
    if region is None:
        region = zone_region(zones, domain.grid.planar(), config)
    return source_receptor_model(domain, gas, filament, term, region, cache=False, threads=config.threads,
                                 base=base, lattice=lattice)


@dataclass
class GasModel:
    """A gas's forward model during one mission and the room cells its candidates were drawn from."""

    model: SourceReceptorModel
    region: np.ndarray  # (ny, nx) bool, the search region so far (coarse pass)


def localise_gas(domain: DispersionDomain, sweep: SweepMap, zones: list[Zone], smooth: np.ndarray,
                 filament: FilamentConfig, term: SourceTermConfig, config: LocaliseConfig,
                 known: GasModel | None = None) -> tuple[list[tuple[SourceEstimate, SourcePosterior | None]],
                                                         GasModel | None]:
    """Every zone's estimate (as :func:`locate_zones`) from the two-pass forward model, and that
    model for the gas's next sweep (``known``: the model so far, extended where the zones reach
    new cells)."""
    if config.estimator == "smoothed_peak":
        return locate_zones(sweep, zones, smooth, config), known
    grid2 = domain.grid.planar()
    region = zone_region(zones, grid2, config)
    model = None if known is None else known.model
    if known is not None:
        new = region & ~known.region
        region = region | known.region
    else:
        new = region
    if new.any():
        model = zone_model(domain, sweep.gas, zones, filament, term, config, new, model, config.coarse)
    found = locate_zones(sweep, zones, smooth, config, model, term)
    if config.coarse > 1:
        spacing = config.coarse * model.solver_grid.resolution  # m between the first pass's candidates
        mass = np.zeros(grid2.shape, dtype=bool)
        for _, post in found:
            order = np.argsort(-post.probability, kind="stable")
            held = int(np.searchsorted(np.cumsum(post.probability[order]), config.refine_mass)) + 1
            mass[tuple(grid2.cell_of(post.candidates[order[:held]]).T)] = True
        fine = near(np.argwhere(mass), grid2.shape, spacing / grid2.resolution) & region
        refined = zone_model(domain, sweep.gas, zones, filament, term, config, fine, model)
        if refined is not model:  # new candidates: the posterior again
            model = refined
            found = locate_zones(sweep, zones, smooth, config, model, term)
    if config.joint and len(found) > 1:
        found = joint_zones(sweep, zones, found, model, term, config)
    return found, GasModel(model, region)


def joint_zones(sweep: SweepMap, zones: list[Zone], found: list, model: SourceReceptorModel,
                term: SourceTermConfig, config: LocaliseConfig) -> list:
    """``found`` with each zone whose own source the whole map does not need taking the estimate
    (and posterior) of the kept source that explains it (:func:`explain_zones`)."""
    fit = explain_zones(sweep, model, np.array([post.mode for _, post in found]),
                        np.array([z.peak_position for z in zones]), term, config.joint_penalty)
    out = []
    for k, (z, (est, post)) in enumerate(zip(zones, found, strict=True)):
        by = fit.explained_by[k]
        if by == k:
            out.append((est, post))
            continue
        kept_est, kept_post = found[by]
        info = dict(kept_est.info) | {"explained_by": by, "own_estimate": est.position.tolist()}
        out.append((SourceEstimate(est.gas, est.method, kept_est.position.copy(), z.index, info), kept_post))
    return out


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
        post = infer_source(view, model, term, candidates, config.threads)
        est = SourceEstimate(sweep.gas, "source_term", post.mode.copy(), z.index, {"posterior": post.summary()})
        out.append((est, post))
    return out
