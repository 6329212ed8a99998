"""Whole-map matching: where is the source of an observed concentration map?

The paper matches one coordinate, the observed peak, against the peaks of a training library; its
stated next step is to match the whole map against a denser library. Here a map (the e-nose
sweep's mean reading per visited cell, or the time-averaged plane) becomes a unit vector over its
cells after a monotone transform (``sqrt`` tempers the plume core so the plume's extent and edges
count too); the similarity of two maps is the cosine of their vectors. A query's estimate is the
mean source of the ``k`` most similar library maps at the same inlet setting, or the query's own
peak moved back by their mean displacement. A sweep map holds readings only where the robot went;
both sides are first smoothed by a normalised Gaussian over the visited cells (width 0: none),
which tempers the plume's turbulent patchiness.

A library on a lattice cannot place a source between its positions. The shift-refined estimate
(mode ``shift``) lifts that floor: a source moved a few cells moves its plume about as much, so
each of the query's most similar library *templates* (the library's time-averaged planes, free of
the sweep's turbulence and seen everywhere) is also tried moved by up to ``radius`` cells in x
and y, scored by the cosine over the query's own observed cells, and the estimate is the mean
source of the ``combine`` best (template, shift) hypotheses.

The estimate, the smoothing width, the transform, ``k`` (or ``radius`` and ``combine``) are
chosen by leave-one-position-out error on the training split; the map gate fires
when the matched source lies more than ``tau`` m from the observed peak, with ``tau`` the
training-F1 maximiser over the same leave-one-out estimates. Nothing looks at the evaluation split.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from smelldiff.correction.gate import f1

TRANSFORMS = ("linear", "sqrt", "log")
MODES = ("source", "transfer", "shift")
KS = (1, 2, 3, 5, 8)
SHIFT_TRANSFORMS = ("linear", "sqrt")
SHIFT_RADII = (2, 3, 4)  # grid cells a template is moved in x and y
SHIFT_COMBINE = (1, 3, 8, 16)  # best (template, shift) hypotheses averaged
SHIFT_CANDIDATES = 8  # most similar templates per query that are tried moved
SMOOTHING_CELLS = (0.0, 1.0, 2.0, 3.0)  # Gaussian widths (grid cells) of the map smoothing tried
TAU_GRID = np.round(np.arange(0.25, 3.0 + 1e-9, 0.05), 4)  # m


@dataclass
class MapLibrary:
    """Simulated maps with known sources: ``maps`` (L, ny, nx), ``sources`` and ``peaks`` (L, 2) m
    (each map's observed peak), ``inlets`` (L,) m/s, ``observed`` (L, ny, nx) bool: the cells that
    hold a reading (None: all), ``templates`` (L, ny, nx): each source's expected map over every
    cell, the time-averaged plane, for the shift-refined estimate (None: the maps)."""

    maps: np.ndarray
    sources: np.ndarray
    peaks: np.ndarray
    inlets: np.ndarray
    observed: np.ndarray | None = None
    templates: np.ndarray | None = None
    FIELDS: ClassVar[tuple[str, ...]] = ("maps", "sources", "peaks", "inlets", "observed", "templates")

    def __post_init__(self):
        if self.observed is None:
            self.observed = np.ones(np.shape(self.maps), dtype=bool)
        if self.templates is None:
            self.templates = self.maps
        sizes = [len(getattr(self, f)) for f in self.FIELDS]
        if len(set(sizes)) != 1:
            raise ValueError("map library sizes disagree: "
                             + ", ".join(f"{n} {f}" for n, f in zip(sizes, self.FIELDS, strict=True)))
        if np.shape(self.templates)[1:] != np.shape(self.maps)[1:]:
            raise ValueError(f"map library templates are {np.shape(self.templates)[1:]} cells, its maps "
                             f"{np.shape(self.maps)[1:]}")

    def __add__(self, other: MapLibrary) -> MapLibrary:
        return MapLibrary(*(np.concatenate([getattr(self, f), getattr(other, f)]) for f in self.FIELDS))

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


def best_first(scores: np.ndarray, k: int) -> np.ndarray:
    """Indices of the ``k`` highest ``scores`` along the last axis, highest first, equal scores in
    index order (so ties resolve the same way on every machine)."""
    index = np.broadcast_to(np.arange(scores.shape[-1]), scores.shape)
    return np.lexsort((index, -scores), axis=-1)[..., :k]


def top_k_estimates(sims: np.ndarray, library: MapLibrary, k: int,
                    peaks: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Estimates from the ``k`` most similar usable library maps of each row of ``sims`` (ties in
    library order): their mean source, or with ``peaks`` (N, 2) the peak moved back by their mean
    displacement. (N, 2) estimates and (N,) best similarity; NaN where no map is usable."""
    order = best_first(sims, k)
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


def shift_hypotheses(query: np.ndarray, observed: np.ndarray, inlets: np.ndarray, library: MapLibrary,
                     cell: float, transform: str, exclude: np.ndarray | None = None,
                     radius: int = max(SHIFT_RADII), candidates: int = SHIFT_CANDIDATES
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The (template, shift) hypotheses of the shift-refined estimate.

    For each of the N queries (``query`` (N, ny, nx), read on its ``observed`` (N, ny, nx) cells),
    the ``candidates`` library templates at its inlet (not ``exclude``-d) most similar over those
    cells, each moved by every (dx, dy) of up to ``radius`` cells (``cell`` m each): the template of
    a source moved by (dx, dy) reads T(y - dy, x - dx), 0 beyond the grid. Returns (N, H) cosine
    scores (rounded to 12 decimals; -inf where fewer templates are usable), (N, H, 2) hypothesised
    sources (m) and (H,) each hypothesis's shift in cells (the larger of |dx|, |dy|),
    H = candidates * (2 radius + 1)^2."""
    if transform not in SHIFT_TRANSFORMS:
        raise ValueError(f"shift-refined transform must be one of {SHIFT_TRANSFORMS}, got {transform!r}")
    r = int(radius)
    d = np.arange(-r, r + 1)
    dy, dx = (a.ravel() for a in np.meshgrid(d, d, indexing="ij"))
    lib = np.maximum(np.asarray(library.templates, dtype=np.float64), 0.0)
    if transform == "sqrt":
        lib = np.sqrt(lib)
    n_lib, ny, nx = lib.shape
    flat, flat_sq = lib.reshape(n_lib, -1), (lib ** 2).reshape(n_lib, -1)
    padded = np.pad(lib, ((0, 0), (r, r), (r, r)))
    usable = library.inlets[None, :] == np.asarray(inlets)[:, None]
    if exclude is not None:
        usable &= ~exclude
    n_h = candidates * len(dx)
    scores = np.full((len(query), n_h), -np.inf)
    positions = np.zeros((len(query), n_h, 2))
    for i in range(len(query)):
        seen = np.asarray(observed[i], dtype=np.float64)
        q = np.maximum(np.asarray(query[i], dtype=np.float64), 0.0) * seen
        q = np.sqrt(q) if transform == "sqrt" else q
        qn = np.linalg.norm(q)
        if qn == 0 or not usable[i].any():
            continue
        q /= qn
        # cosine over the observed cells: <q, T> / |T restricted to them|
        sims = np.round(flat @ q.ravel() / np.sqrt(np.maximum(flat_sq @ seen.ravel(), 1e-300)), 12)
        sims = np.where(usable[i], sims, -np.inf)
        order = best_first(sims, min(candidates, int(usable[i].sum())))
        rows = np.flatnonzero(seen.any(axis=1))  # only rows holding a reading count (a sweep's lanes)
        chosen = padded[order]
        q_rows, seen_rows = q[rows], seen[rows]
        num = np.empty((len(order), len(dx)))
        den = np.empty((len(order), len(dx)))
        # the template moved by (b, a) cells reads T(y - a, x - b)
        for j, (a, b) in enumerate(zip(dy, dx, strict=True)):
            window = chosen[:, rows + r - a, r - b:r - b + nx]
            num[:, j] = np.einsum("cyx,yx->c", window, q_rows)
            den[:, j] = np.einsum("cyx,yx->c", window * window, seen_rows)
        s = np.round(num / np.sqrt(np.maximum(den, 1e-300)), 12)
        scores[i, :s.size] = s.ravel()
        positions[i, :s.size] = (library.sources[order][:, None, :]
                                 + cell * np.column_stack([dx, dy])[None]).reshape(-1, 2)
    return scores, positions, np.tile(np.maximum(np.abs(dx), np.abs(dy)), candidates)


def shift_estimates(scores: np.ndarray, positions: np.ndarray, reach: np.ndarray, radius: int,
                    combine: int) -> np.ndarray:
    """(N, 2) mean source of the ``combine`` best hypotheses of :func:`shift_hypotheses` that move
    their template by at most ``radius`` cells (ties in hypothesis order); NaN without any."""
    s = np.where(reach[None, :] <= radius, scores, -np.inf)
    order = best_first(s, combine)
    best = np.take_along_axis(s, order, axis=1)
    picked = np.take_along_axis(positions, order[..., None], axis=1)
    ok = np.isfinite(best)
    count = ok.sum(axis=1)
    total = np.where(ok[..., None], picked, 0.0).sum(axis=1)
    return np.divide(total, count[:, None], out=np.full((len(s), 2), np.nan), where=count[:, None] > 0)


def choose_shift_matching(query: np.ndarray, observed: np.ndarray, inlets: np.ndarray, sources: np.ndarray,
                          library: MapLibrary, cell: float, exclude: np.ndarray) -> tuple[dict, np.ndarray]:
    """Transform, ``radius`` and ``combine`` of the shift-refined estimate with the lowest
    leave-one-position-out mean error (ties: the earlier in ``SHIFT_TRANSFORMS``, the smaller radius,
    the fewer hypotheses); the choice and its (N, 2) leave-one-out estimates."""
    errors, estimates = {}, {}
    for t in SHIFT_TRANSFORMS:
        hyp = shift_hypotheses(query, observed, inlets, library, cell, t, exclude)
        for radius in SHIFT_RADII:
            for combine in SHIFT_COMBINE:
                est = shift_estimates(*hyp, radius, combine)
                errors[(t, radius, combine)] = float(np.nanmean(np.linalg.norm(est - sources, axis=1)))
                estimates[(t, radius, combine)] = est
    best = min(errors, key=lambda c: (errors[c], SHIFT_TRANSFORMS.index(c[0]), c[1], c[2]))
    t, radius, combine = best
    return ({"mode": "shift", "transform": t, "radius_cells": radius, "combine": combine, "loo_error": errors[best],
             "loo_errors": {f"shift/{tt}/r={rr}/c={cc}": e for (tt, rr, cc), e in errors.items()}},
            estimates[best])


def choose_smoothed_matching(query: np.ndarray, observed: np.ndarray, inlets: np.ndarray,
                             sources: np.ndarray, peaks: np.ndarray, library: MapLibrary,
                             exclude: np.ndarray, cell: float | None = None) -> tuple[dict, np.ndarray, MapLibrary]:
    """:func:`choose_matching` at every width of ``SMOOTHING_CELLS``, queries (with their
    ``observed`` masks) and library smoothed alike, and with ``cell`` (the maps' grid spacing, m)
    the shift-refined estimate on the unsmoothed readings (:func:`choose_shift_matching`); the
    lowest leave-one-out error wins (ties: the narrower width, then the plain matching). The choice
    (with ``smoothing_cells``), its (N, 2) leave-one-out estimates and the library as the choice
    reads it (smoothed at the chosen width); :func:`estimate_sources` applies it."""
    best = None
    for sigma in SMOOTHING_CELLS:
        smoothed = library.smoothed(sigma)
        choice, loo = choose_matching(smooth_maps(query, observed, sigma), inlets, sources, peaks, smoothed, exclude)
        if best is None or choice["loo_error"] < best[0]["loo_error"]:
            best = ({"smoothing_cells": sigma} | choice, loo, smoothed)
    if cell is not None:
        choice, loo = choose_shift_matching(query, observed, inlets, sources, library, cell, exclude)
        if choice["loo_error"] < best[0]["loo_error"]:
            best = ({"smoothing_cells": 0.0, "cell": float(cell)} | choice, loo, library)
    return best


def estimate_sources(choice: dict, query: np.ndarray, observed: np.ndarray, inlets: np.ndarray,
                     library: MapLibrary, peaks: np.ndarray) -> np.ndarray:
    """(N, 2) source estimates of new queries (with their ``observed`` masks and observed ``peaks``)
    under a choice of :func:`choose_smoothed_matching` and the library it returned; NaN where no
    library map is usable."""
    if choice["mode"] == "shift":
        hyp = shift_hypotheses(query, observed, inlets, library, choice["cell"], choice["transform"],
                               radius=choice["radius_cells"])
        return shift_estimates(*hyp, choice["radius_cells"], choice["combine"])
    est, _ = match_sources(smooth_maps(query, observed, choice["smoothing_cells"]), inlets, library,
                           choice["transform"], choice["k"], None, peaks if choice["mode"] == "transfer" else None)
    return est


def choose_matching(query: np.ndarray, inlets: np.ndarray, sources: np.ndarray, peaks: np.ndarray,
                    library: MapLibrary, exclude: np.ndarray) -> tuple[dict, np.ndarray]:
    """Estimate (library ``source`` or displacement ``transfer``), transform and k with the lowest
    leave-one-position-out mean error over the training queries (``exclude`` keeps each query off
    library maps of its own position); the choice and its (N, 2) leave-one-out estimates."""
    sims = {t: similarities(query, inlets, library, t, exclude) for t in TRANSFORMS}
    errors, estimates = {}, {}
    for mode in ("source", "transfer"):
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
    shift = np.linalg.norm(matched - peaks, axis=1)
    scores = [f1(shift > t, displaced) for t in TAU_GRID]
    i = int(np.argmax(scores))
    return {"tau": float(TAU_GRID[i]), "train_f1": float(scores[i])}
