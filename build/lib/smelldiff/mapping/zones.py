"""Gas zones from a SweepMap: Gaussian smoothing, an adaptive threshold, connected components.

Smoothing is a normalised convolution, S = G * (m o) / G * o with o the observed-cell mask and
m the cell means, so unobserved cells between sweep lanes are filled from their neighbours and
never count as zeros. S is defined where the smoothed observation weight G * o reaches
``support`` x its maximum.

Adaptive threshold (per gas): tau = max(floor_ppm, fraction x max S). A zone is an 8-connected
component of supported cells with S >= tau. A map whose peak is below ``floor_ppm`` has no zone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from smelldiff.sensing.sweep_map import SweepMap


@dataclass(frozen=True)
class ZoneConfig:
    sigma: float = 0.25  # m, Gaussian smoothing std
    fraction: float = 0.3  # of the smoothed peak
    floor_ppm: float = 0.1  # detection floor
    support: float = 0.05  # minimum relative smoothed observation weight
    min_cells: int = 3


@dataclass
class Zone:
    """cells : (K, 2) [iy, ix]; area in m^2; peak (ppm) at peak_position [x, y] m; mean ppm."""

    gas: str
    index: int
    cells: np.ndarray
    area: float
    peak: float
    peak_position: np.ndarray
    mean: float
    threshold: float


def smooth_map(sweep: SweepMap, sigma: float, support: float = 0.05) -> np.ndarray:
    """Normalised-convolution smoothing; NaN outside the supported cells. (ny, nx) ppm."""
    s_cells = sigma / sweep.grid.resolution
    obs = sweep.observed.astype(float)
    weight = ndimage.gaussian_filter(obs, s_cells, mode="constant")
    value = ndimage.gaussian_filter(sweep.mean * obs, s_cells, mode="constant")
    ok = weight >= support * max(weight.max(), 1e-300)
    return np.where(ok, value / np.where(ok, weight, 1.0), np.nan)


def extract_zones(sweep: SweepMap, config: ZoneConfig = ZoneConfig()) -> tuple[list[Zone], np.ndarray]:
    """Zones of one gas (largest peak first) and the smoothed map they came from."""
    smooth = smooth_map(sweep, config.sigma, config.support)
    peak = float(np.nanmax(smooth)) if np.isfinite(smooth).any() else 0.0
    if peak < config.floor_ppm:
        return [], smooth
    tau = max(config.floor_ppm, config.fraction * peak)
    mask = np.nan_to_num(smooth, nan=-np.inf) >= tau
    labels, n = ndimage.label(mask, structure=np.ones((3, 3)))
    zones = []
    grid = sweep.grid
    for k in range(1, n + 1):
        cells = np.argwhere(labels == k)
        if len(cells) < config.min_cells:
            continue
        vals = smooth[labels == k]
        top = cells[int(np.argmax(vals))]
        zones.append(Zone(sweep.gas, 0, cells, len(cells) * grid.resolution**2, float(vals.max()),
                          grid.centre_of(top), float(vals.mean()), tau))
    zones.sort(key=lambda z: -z.peak)
    for i, z in enumerate(zones):
        z.index = i
    return zones, smooth
