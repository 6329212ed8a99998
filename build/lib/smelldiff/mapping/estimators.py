"""Source estimators on a gas zone: smoothed peak, concentration-weighted centroid, plume posterior,
and the peak of a Kernel DM+V map. Each returns a :class:`SourceEstimate` with the method's name.

Plume posterior: candidate sources are the room's free cells (uniform prior). For candidate s
with local wind w (mean flow within 0.4 m of s, speed U, direction e), an observed cell at
downwind distance d = (x - s).e and crosswind distance r is predicted as

    p(x | s) = (sigma0 / sigma(d)) exp(-r^2 / (2 sigma(d)^2)) for d > 0, exp(-d^2 / (2 sigma0^2)) upwind,
    sigma(d)^2 = sigma0^2 + 2 K d / U   (K the filament-matched diffusivity),

the amplitude is fitted by least squares and the noise variance profiled out, so
log L(s) = -N/2 log(RSS(s) / N) over the N observed cells. The estimate is the posterior mode.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from smelldiff.flow.field import FlowField
from smelldiff.mapping.kernel_dmv import kernel_dmv
from smelldiff.mapping.zones import Zone
from smelldiff.sensing.sweep_map import SweepMap


@dataclass
class SourceEstimate:
    gas: str
    method: str
    position: np.ndarray  # [x, y] m
    zone: int
    info: dict = field(default_factory=dict)


def smoothed_peak(zone: Zone, smooth: np.ndarray) -> SourceEstimate:
    return SourceEstimate(zone.gas, "smoothed_peak", zone.peak_position.copy(), zone.index)


def zone_centroid(zone: Zone, smooth: np.ndarray, grid) -> SourceEstimate:
    w = smooth[tuple(zone.cells.T)]
    centres = grid.centre_of(zone.cells)
    return SourceEstimate(zone.gas, "zone_centroid", (centres * w[:, None]).sum(0) / w.sum(), zone.index)


def plume_posterior(zone: Zone, sweep: SweepMap, flow: FlowField, free: np.ndarray, diffusivity: float,
                    sigma0: float = 0.1, min_speed: float = 0.05) -> SourceEstimate:
    """Posterior mode over candidate free cells (see the module docstring)."""
    grid = sweep.grid
    obs = np.argwhere(sweep.observed)
    x = grid.centre_of(obs)  # (N, 2)
    o = sweep.mean[tuple(obs.T)]
    cand_cells = np.argwhere(free)
    s = grid.centre_of(cand_cells)  # (M, 2)
    wind = flow.velocity[tuple(cand_cells.T)] if flow.ndim == 2 else flow.velocity[0][tuple(cand_cells.T)][:, :2]
    speed = np.maximum(np.linalg.norm(wind, axis=1), min_speed)
    e = wind / np.maximum(np.linalg.norm(wind, axis=1), 1e-12)[:, None]
    e[np.linalg.norm(wind, axis=1) < 1e-12] = [1.0, 0.0]
    log_l = np.empty(len(s))
    for start in range(0, len(s), 512):  # blocks keep the (M, N) work arrays small
        sl = slice(start, start + 512)
        dvec = x[None, :, :] - s[sl, None, :]
        d = (dvec * e[sl, None, :]).sum(-1)
        r = dvec[..., 0] * -e[sl, None, 1] + dvec[..., 1] * e[sl, None, 0]
        var = sigma0**2 + 2.0 * diffusivity * np.maximum(d, 0.0) / speed[sl, None]
        downwind = np.sqrt(sigma0**2 / var) * np.exp(-0.5 * r**2 / var)
        p = np.where(d > 0, downwind, np.exp(-0.5 * (d**2 + r**2) / sigma0**2))
        pp = (p * p).sum(1)
        a = np.maximum((p * o).sum(1) / np.maximum(pp, 1e-300), 0.0)
        rss = ((o[None, :] - a[:, None] * p) ** 2).sum(1)
        log_l[sl] = -0.5 * len(o) * np.log(np.maximum(rss, 1e-300) / len(o))
    post = np.exp(log_l - log_l.max())
    post /= post.sum()
    best = int(np.argmax(post))
    return SourceEstimate(zone.gas, "plume_posterior", s[best], zone.index,
                          {"posterior_max": float(post[best]),
                           "posterior_mean": (post[:, None] * s).sum(0).tolist()})


def kernel_dmv_peak(zone: Zone, points: np.ndarray, values: np.ndarray, grid, wind=None) -> SourceEstimate:
    """Peak of the Kernel DM+V mean map within the zone (wind-stretched when ``wind`` is given)."""
    mean, _, _ = kernel_dmv(points, values, grid, wind=wind)
    vals = mean[tuple(zone.cells.T)]
    top = zone.cells[int(np.argmax(vals))]
    name = "kernel_dmvw_peak" if wind is not None else "kernel_dmv_peak"
    return SourceEstimate(zone.gas, name, grid.centre_of(top), zone.index)
