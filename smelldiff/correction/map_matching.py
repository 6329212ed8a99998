"""Whole-map matching: where is the source of an observed concentration map?

The paper matches one coordinate, the observed peak, against the peaks of a training library; its
stated next step is to match the whole map against a denser library. Here a map (the e-nose
sweep's mean reading per visited cell, or the time-averaged plane) becomes a unit vector over its
cells after a monotone transform (``sqrt`` tempers the plume core so the plume's extent and edges
count too); the similarity of two maps is the cosine of their vectors. A query's estimate is the
mean source of the ``k`` most similar library maps at the same inlet setting, or the query's own
peak moved back by their mean displacement. The estimate, the transform and ``k`` are chosen by
leave-one-position-out error on the training split; the map gate fires when the matched source
lies more than ``tau`` m from the observed peak, with ``tau`` the training-F1 maximiser over the
same leave-one-out estimates. Nothing looks at the evaluation split.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TRANSFORMS = ("linear", "sqrt", "log")
MODES = ("source", "transfer")
KS = (1, 2, 3, 5, 8)
TAU_GRID = np.round(np.arange(0.25, 3.0 + 1e-9, 0.05), 4)  # m


@dataclass
class MapLibrary:
    """Simulated maps with known sources: ``maps`` (L, ny, nx), ``sources`` and ``peaks`` (L, 2) m
    (each map's observed peak), ``inlets`` (L,) m/s."""

    maps: np.ndarray
    sources: np.ndarray
    peaks: np.ndarray
    inlets: np.ndarray

    def __post_init__(self):
        if not (len(self.maps) == len(self.sources) == len(self.peaks) == len(self.inlets)):
            raise ValueError(f"map library sizes disagree: {len(self.maps)} maps, {len(self.sources)} sources, "
                             f"{len(self.peaks)} peaks, {len(self.inlets)} inlets")

    def __add__(self, other: MapLibrary) -> MapLibrary:
        return MapLibrary(*(np.concatenate([a, b]) for a, b in ((self.maps, other.maps), (self.sources, other.sources),
                                                                 (self.peaks, other.peaks),
                                                                 (self.inlets, other.inlets))))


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
