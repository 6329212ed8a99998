"""Which of a gas's zones are leaks of their own: model selection over the zones' sources.

A plume that the zone threshold splits (a meandering plume, one cut by an obstacle's wake) gives
several zones of one gas, and each zone's posterior, read from that zone's cells alone, is then a
source of its own; the weaker parts of the plume put theirs where nothing leaks. Whether the
sweep needs a source at each zone is a question of the whole map: every reading of the gas is
predicted by the sum of the chosen sources (the forward model is linear in the release rates,
:mod:`smelldiff.mapping.source_term`), with the same log-normal likelihood, floor and tempering as
one source's posterior, and each source's rate and candidate height profiled by coordinate
ascent. Among the subsets of the zones' sources, the one with the largest tempered log-likelihood
minus ``penalty`` per source is kept. The default penalty is the Bayesian information criterion's
(1.5 log N_eff for a source's position and rate, N_eff the readings divided by the tempering
``temperature``, the number of independent readings that the tempering assumes). A zone whose
source is not kept is explained by the kept source that predicts the most at its peak; it keeps
its own cells and takes that source's estimate.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from smelldiff.mapping.source_term import SourceReceptorModel, SourceTermConfig
from smelldiff.sensing.sweep_map import SweepMap

MAX_EXHAUSTIVE = 5  # zones up to which every subset is scored; beyond, backward elimination
SWEEPS = 3  # coordinate-ascent rounds over the sources' rates and heights


@dataclass(frozen=True)
class JointFit:
    """Sources ``kept`` (indices into the zones' sources), the tempered log-likelihood of each
    subset scored {subset: value}, and ``explained_by`` {zone: kept zone} for every zone."""

    kept: tuple[int, ...]
    scores: dict
    explained_by: dict
    penalty: float


def bic_penalty(readings: int, config: SourceTermConfig) -> float:
    """1.5 log(N / temperature): the information criterion's price of one more source (x, y, rate)."""
    return 1.5 * float(np.log(max(readings / config.temperature, 1.0 + 1e-9)))


def _fit(ly: np.ndarray, f: float, g: np.ndarray, scale: np.ndarray, steps: np.ndarray,
         config: SourceTermConfig) -> tuple[float, np.ndarray, np.ndarray]:
    """Tempered log-likelihood of readings ``ly`` = log(y + f) (N,) under the sum of sources with
    unit responses ``g`` (K, H, N) (height h of source k), rates and heights profiled by
    coordinate ascent from each source's own best height at its scale; returns it, the rates (K,)
    and the heights' indices (K,)."""
    k_n = g.shape[0]
    rate = scale.copy()
    height = np.zeros(k_n, dtype=int)
    for k in range(k_n):  # start: each source alone at its best height and rate
        sse = ((ly[None, None, :] - np.log(scale[k] * steps[:, None, None] * g[k][None] + f)) ** 2).sum(axis=2)
        q, h = np.unravel_index(int(np.argmin(sse)), sse.shape)
        rate[k], height[k] = scale[k] * steps[q], h
    contrib = rate[:, None] * g[np.arange(k_n), height]
    for _ in range(SWEEPS if k_n > 1 else 0):
        for k in range(k_n):
            rest = contrib.sum(axis=0) - contrib[k]
            trial = scale[k] * steps[:, None, None] * g[k][None]  # (Q, H, N)
            sse = ((ly[None, None, :] - np.log(trial + rest[None, None, :] + f)) ** 2).sum(axis=2)
            q, h = np.unravel_index(int(np.argmin(sse)), sse.shape)
            contrib[k] = trial[q, h]
            rate[k], height[k] = scale[k] * steps[q], h
    sse = float(((ly - np.log(contrib.sum(axis=0) + f)) ** 2).sum())
    return -0.5 * sse / config.sigma**2 / config.temperature, rate, height


def explain_zones(sweep: SweepMap, model: SourceReceptorModel, sources: np.ndarray, peaks: np.ndarray,
                  config: SourceTermConfig = SourceTermConfig(), penalty: float | None = None) -> JointFit:
    """The subset of the zones' ``sources`` (K, 2) m that best explains every reading of ``sweep``
    (see the module docstring); ``peaks`` (K, 2) m are the zones' peak positions (where a dropped
    zone looks for the kept source that explains it). ``penalty`` per source (tempered
    log-likelihood units; default :func:`bic_penalty`)."""
    sources = np.atleast_2d(np.asarray(sources, dtype=float))
    k_n = len(sources)
    if k_n == 1:
        return JointFit((0,), {}, {0: 0}, 0.0)
    observed = sweep.observed
    y = np.maximum(sweep.mean[observed], 0.0)
    f = config.floor * float(y.max())
    ly = np.log(y + f)
    g, covered = model.responses(sources, observed)  # (H, K, N), (H, K)
    g = np.where(covered[:, :, None], g, 0.0).transpose(1, 0, 2)  # (K, H, N)
    scale = float(y.max()) / np.maximum(g.max(axis=(1, 2)), 1e-300)
    steps = 10.0 ** np.linspace(*config.rate_decades, config.rate_steps)
    pen = bic_penalty(len(y), config) if penalty is None else float(penalty)

    fits: dict = {}  # subset -> (tempered log-likelihood, rates, heights)

    def score(subset: tuple[int, ...]) -> float:
        fits[subset] = _fit(ly, f, g[list(subset)], scale[list(subset)], steps, config)
        return fits[subset][0] - pen * len(subset)

    scores: dict = {}
    if k_n <= MAX_EXHAUSTIVE:
        for n in range(1, k_n + 1):
            for subset in combinations(range(k_n), n):
                scores[subset] = score(subset)
        kept = max(scores, key=lambda s: (scores[s], -len(s)))
    else:  # backward elimination: drop the source whose removal scores best while that helps
        kept = tuple(range(k_n))
        scores[kept] = score(kept)
        while len(kept) > 1:
            trials = [tuple(i for i in kept if i != j) for j in kept]
            for s in trials:
                scores[s] = score(s)
            best = max(trials, key=lambda s: scores[s])
            if scores[best] < scores[kept]:
                break
            kept = best
    # a dropped zone: the kept source whose fitted plume is strongest at the zone's peak
    _, rate, height = fits[kept]
    cells = sweep.grid.cell_of(np.atleast_2d(np.asarray(peaks, dtype=float)))
    at_peaks = model.table[:, cells[:, 0], cells[:, 1]].astype(np.float64)  # (M, zones)
    by_layer = np.stack([model.blend(sources[list(kept)], int(layer))[0] @ at_peaks for layer in model.layers])
    reach = rate[:, None] * by_layer[height, np.arange(len(kept))]  # (kept, zones)
    explained = {z: z if z in kept else kept[int(np.argmax(reach[:, z]))] for z in range(k_n)}
    return JointFit(tuple(kept), scores, explained, pen)
