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


def match_sources(query: np.ndarray, inlets: np.ndarray, library: MapLibrary, transform: str, k: int,
                  exclude: np.ndarray | None = None, peaks: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` most similar library maps at each query's inlet give the estimate: their mean
    source, or, with the queries' own ``peaks`` (N, 2), the peak moved back by their mean
    displacement (peak - source), which keeps the query's own resolution where the library is
    sparse. Returns (N, 2) estimates and (N,) best cosine similarity. ``exclude`` (N, L): library
    entries a query may not use.
    Similarities equal to 12 decimals tie and are ordered by library position. A query with no
    usable library map keeps NaN."""
    q, lib = map_vectors(query, transform), map_vectors(library.maps, transform)
    sims = np.round(q @ lib.T, 12)  # (N, L); rounded so equal maps tie whatever the rounding noise
    usable = library.inlets[None, :] == np.asarray(inlets)[:, None]
    if exclude is not None:
        usable &= ~exclude
    sims = np.where(usable, sims, -np.inf)
    est = np.full((len(q), 2), np.nan)
    best = np.full(len(q), np.nan)
    order = np.arange(sims.shape[1])
    for i in range(len(q)):
        n = int(usable[i].sum())
        if not n:
            continue
        top = np.lexsort((order, -sims[i]))[: min(k, n)]
        if peaks is None:
            est[i] = library.sources[top].mean(axis=0)
        else:
            est[i] = peaks[i] - (library.peaks[top] - library.sources[top]).mean(axis=0)
        best[i] = sims[i, top[0]]
    return est, best


def choose_matching(query: np.ndarray, inlets: np.ndarray, sources: np.ndarray, peaks: np.ndarray,
                    library: MapLibrary, exclude: np.ndarray) -> dict:
    """Estimate (library ``source`` or displacement ``transfer``), transform and k with the lowest
    leave-one-position-out mean error over the training queries (``exclude`` keeps each query off
    library maps of its own position)."""
    errors = {}
    for mode in MODES:
        for t in TRANSFORMS:
            for k in KS:
                est, _ = match_sources(query, inlets, library, t, k, exclude, peaks if mode == "transfer" else None)
                errors[(mode, t, k)] = float(np.nanmean(np.linalg.norm(est - sources, axis=1)))
    mode, t, k = min(errors, key=lambda c: (errors[c], MODES.index(c[0]), TRANSFORMS.index(c[1]), c[2]))
    return {"mode": mode, "transform": t, "k": k, "loo_error": errors[(mode, t, k)],
            "loo_errors": {f"{m}/{tt}/k={kk}": e for (m, tt, kk), e in errors.items()}}


def fit_map_gate(matched: np.ndarray, peaks: np.ndarray, displaced: np.ndarray) -> dict:
    """``tau`` (m): the gate fires when the matched source is more than tau from the peak; the
    training-F1 maximiser on a 0.05 m grid (ties: the smallest tau)."""
    from smelldiff.correction.analysis import f1

    shift = np.linalg.norm(matched - peaks, axis=1)
    scores = [f1(shift > t, displaced) for t in TAU_GRID]
    i = int(np.argmax(scores))
    return {"tau": float(TAU_GRID[i]), "train_f1": float(scores[i])}
