"""Whole-map matching: where is the source of an observed concentration map?

The paper matches one coordinate, the observed peak, against the peaks of a training library; its
stated next step is to match the whole map against a denser library. Here a map (the e-nose
sweep's mean reading per visited cell, or the time-averaged plane) becomes a unit vector over its
cells after a monotone transform (``sqrt`` tempers the plume core so the plume's extent and edges
count too); the similarity of two maps is the cosine of their vectors. A query's estimate is the
mean source of the ``k`` most similar library maps at the same inlet setting, or the query's own
peak moved back by their mean displacement. A sweep map holds readings only where the robot went;
both sides are first smoothed by a normalised Gaussian over the visited cells (width 0: none),
which tempers the plume's turbulent patchiness. The estimate, the smoothing width, the transform
and ``k`` are chosen by leave-one-position-out error on the training split; the map gate fires
when the matched source lies more than ``tau`` m from the observed peak, with ``tau`` the
training-F1 maximiser over the same leave-one-out estimates. Nothing looks at the evaluation split.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

TRANSFORMS = ("linear", "sqrt", "log")
MODES = ("source", "transfer")
KS = (1, 2, 3, 5, 8)
SMOOTHING_CELLS = (0.0, 1.0, 2.0, 3.0)  # Gaussian widths (grid cells) of the map smoothing tried
TAU_GRID = np.round(np.arange(0.25, 3.0 + 1e-9, 0.05), 4)  # m


@dataclass
class MapLibrary:
    """Simulated maps with known sources: ``maps`` (L, ny, nx), ``sources`` and ``peaks`` (L, 2) m
    (each map's observed peak), ``inlets`` (L,) m/s, ``observed`` (L, ny, nx) bool: the cells that
    hold a reading (None: all)."""

    maps: np.ndarray
    sources: np.ndarray
    peaks: np.ndarray
    inlets: np.ndarray
    observed: np.ndarray | None = None

    def __post_init__(self):
        if self.observed is None:
            self.observed = np.ones(np.shape(self.maps), dtype=bool)
        if not (len(self.maps) == len(self.sources) == len(self.peaks) == len(self.inlets) == len(self.observed)):
            raise ValueError(f"map library sizes disagree: {len(self.maps)} maps, {len(self.sources)} sources, "
                             f"{len(self.peaks)} peaks, {len(self.inlets)} inlets, {len(self.observed)} masks")

    def __add__(self, other: MapLibrary) -> MapLibrary:
        return MapLibrary(*(np.concatenate([getattr(self, f), getattr(other, f)])
                            for f in ("maps", "sources", "peaks", "inlets", "observed")))

    def smoothed(self, sigma: float) -> MapLibrary:
        """The library with its maps smoothed by :func:`smooth_maps`."""
        return replace(self, maps=smooth_maps(self.maps, self.observed, sigma))


def smooth_maps(maps: np.ndarray, observed: np.ndarray, sigma: float) -> np.ndarray:
    """(N, ny, nx) maps smoothed over their ``observed`` (N, ny, nx) bool cells by a normalised Gaussian
    of width ``sigma`` grid cells: sum(w * reading) / sum(w) over observed cells, 0 where the
    observed weight is below 1e-3 (far from any reading). ``sigma`` 0 returns the maps unchanged."""
    if sigma == 0:
        return maps
    from scipy.ndimage import gaussian_filter

    seen = np.asarray(observed, dtype=bool)
    num = gaussian_filter(np.where(seen, maps, 0.0).astype(np.float64), (0, sigma, sigma))
    den = gaussian_filter(seen.astype(np.float64), (0, sigma, sigma))
    return np.divide(num, den, out=np.zeros_like(num), where=den > 1e-3)


def map_vectors(maps: np.ndarray, transform: str) -> np.ndarray:
    """(N, ny * nx) unit vectors of (N, ny, nx) non-negative maps (an all-zero map stays zero)."""
    if transform not in TRANSFORMS:
        raise ValueError(f"map transform must be one of {TRANSFORMS}, got {transform!r}")
    x = np.maximum(np.asarray(maps, dtype=np.float64).reshape(len(maps), -1), 0.0)
    if transform == "sqrt":
        x = np.sqrt(x)
    elif transform == "log":
        x = np.log1p(x / np.maximum(x.max(axis=1, keepdims=True), 1e-300) * 100.0)
    norm = np.linalg.norm(x, axis=1, keepdims=True)
    return np.divide(x, norm, out=np.zeros_like(x), where=norm > 0)


def similarities(query: np.ndarray, inlets: np.ndarray, library: MapLibrary, transform: str,
                 exclude: np.ndarray | None = None) -> np.ndarray:
    """(N, L) cosine similarities of the queries' maps to the library's, rounded to 12 decimals so
    equal maps tie whatever the rounding noise; -inf for a library map at another inlet setting or
    excluded by ``exclude`` (N, L)."""
    sims = np.round(map_vectors(query, transform) @ map_vectors(library.maps, transform).T, 12)
    usable = library.inlets[None, :] == np.asarray(inlets)[:, None]
    if exclude is not None:
        usable &= ~exclude
    return np.where(usable, sims, -np.inf)


def top_k_estimates(sims: np.ndarray, library: MapLibrary, k: int,
                    peaks: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Estimates from the ``k`` most similar usable library maps of each row of ``sims`` (ties in
    library order): their mean source, or with ``peaks`` (N, 2) the peak moved back by their mean
    displacement. (N, 2) estimates and (N,) best similarity; NaN where no map is usable."""
    n_lib = sims.shape[1]
    order = np.lexsort((np.broadcast_to(np.arange(n_lib), sims.shape), -sims), axis=-1)[:, :k]
    take = np.minimum(k, np.isfinite(sims).sum(axis=1))
    values = library.sources if peaks is None else library.peaks - library.sources
    mean = np.full((len(sims), 2), np.nan)
    full = take == k
    mean[full] = values[order[full]].mean(axis=1)
    for i in np.flatnonzero((take > 0) & ~full):  # fewer usable maps than k
        mean[i] = values[order[i, :take[i]]].mean(axis=0)
    best = np.where(take > 0, sims[np.arange(len(sims)), order[:, 0]], np.nan)
    return (mean if peaks is None else peaks - mean), best


def match_sources(query: np.ndarray, inlets: np.ndarray, library: MapLibrary, transform: str, k: int,
                  exclude: np.ndarray | None = None, peaks: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` most similar library maps at each query's inlet give the estimate: their mean
    source, or, with the queries' own ``peaks`` (N, 2), the peak moved back by their mean
    displacement (peak - source), which keeps the query's own resolution where the library is
    sparse. Returns (N, 2) estimates and (N,) best cosine similarity. ``exclude`` (N, L): library
    entries a query may not use. Similarities equal to 12 decimals tie and are ordered by library
    position. A query with no usable library map keeps NaN."""
    return top_k_estimates(similarities(query, inlets, library, transform, exclude), library, k, peaks)


def choose_smoothed_matching(query: np.ndarray, observed: np.ndarray, inlets: np.ndarray,
                             sources: np.ndarray, peaks: np.ndarray, library: MapLibrary,
                             exclude: np.ndarray) -> tuple[dict, np.ndarray, MapLibrary]:
    """:func:`choose_matching` at every width of ``SMOOTHING_CELLS``, queries (with their
    ``observed`` masks) and library smoothed alike; the lowest leave-one-out error wins (ties: the
    narrower width). The choice (with ``smoothing_cells``), its (N, 2) leave-one-out estimates and
    the library smoothed at the chosen width."""
    best = None
    for sigma in SMOOTHING_CELLS:
        smoothed = library.smoothed(sigma)
        choice, loo = choose_matching(smooth_maps(query, observed, sigma), inlets, sources, peaks, smoothed, exclude)
        if best is None or choice["loo_error"] < best[0]["loo_error"]:
            best = ({"smoothing_cells": sigma} | choice, loo, smoothed)
    return best


def choose_matching(query: np.ndarray, inlets: np.ndarray, sources: np.ndarray, peaks: np.ndarray,
                    library: MapLibrary, exclude: np.ndarray) -> tuple[dict, np.ndarray]:
    """Estimate (library ``source`` or displacement ``transfer``), transform and k with the lowest
    leave-one-position-out mean error over the training queries (``exclude`` keeps each query off
    library maps of its own position); the choice and its (N, 2) leave-one-out estimates."""
    sims = {t: similarities(query, inlets, library, t, exclude) for t in TRANSFORMS}
    errors, estimates = {}, {}
    for mode in MODES:
        for t in TRANSFORMS:
            for k in KS:
                est, _ = top_k_estimates(sims[t], library, k, peaks if mode == "transfer" else None)
                errors[(mode, t, k)] = float(np.nanmean(np.linalg.norm(est - sources, axis=1)))
                estimates[(mode, t, k)] = est
    best = min(errors, key=lambda c: (errors[c], MODES.index(c[0]), TRANSFORMS.index(c[1]), c[2]))
    mode, t, k = best
    return ({"mode": mode, "transform": t, "k": k, "loo_error": errors[best],
             "loo_errors": {f"{m}/{tt}/k={kk}": e for (m, tt, kk), e in errors.items()}}, estimates[best])


def fit_map_gate(matched: np.ndarray, peaks: np.ndarray, displaced: np.ndarray) -> dict:
    """``tau`` (m): the gate fires when the matched source is more than tau from the peak; the
    training-F1 maximiser on a 0.05 m grid (ties: the smallest tau)."""
    from smelldiff.correction.analysis import f1

    shift = np.linalg.norm(matched - peaks, axis=1)
    scores = [f1(shift > t, displaced) for t in TAU_GRID]
    i = int(np.argmax(scores))
    return {"tau": float(TAU_GRID[i]), "train_f1": float(scores[i])}
