"""Kernel DM+V gas distribution mapping (Lilienthal et al. 2009) and its wind-stretched variant.

For each cell k: w_i = K(x_i - x_k), W = sum w, R = sum w r, alpha = 1 - exp(-(W / sigma_W)^2),
mean = alpha R / W + (1 - alpha) r0 (r0 = mean reading), and the variance likewise from
sum w (r_i - mean_k(i))^2. K is an isotropic Gaussian of std ``sigma`` cut at 3 sigma; with
wind, each sample's kernel is an ellipse with semi-axes a = sigma + s|w| along the wind and
b = sigma^2 / (sigma + s|w|) across it (DM+V/W). Defaults follow MRPT.
"""

from __future__ import annotations

import numpy as np

from smelldiff.world.grid import Grid


def kernel_dmv(points: np.ndarray, values: np.ndarray, grid: Grid, sigma: float = 0.15, sigma_w: float = 0.05,
               wind: np.ndarray | None = None, stretch: float = 0.5, cutoff: float = 3.0):
    """Mean, variance and confidence maps (ny, nx) from samples ``points`` (N, >=2) m, ``values`` (N,)."""
    pts = np.asarray(points, dtype=float)[:, :2]
    vals = np.asarray(values, dtype=float)
    centres = grid.cell_centres().reshape(-1, 2)
    n_cells = len(centres)
    W = np.zeros(n_cells)
    R = np.zeros(n_cells)
    weights = []
    for i, p in enumerate(pts):
        d = centres - p
        if wind is None:
            q = (d**2).sum(1) / sigma**2
            reach = cutoff * sigma
        else:
            w = np.asarray(wind[i], dtype=float)[:2]
            speed = np.linalg.norm(w)
            e = w / speed if speed > 1e-12 else np.array([1.0, 0.0])
            a = sigma + stretch * speed
            b = sigma**2 / a
            along, across = d @ e, d @ np.array([-e[1], e[0]])
            q = (along / a) ** 2 + (across / b) ** 2
            reach = cutoff * a
        near = (np.abs(d) <= reach).all(1) & (q <= cutoff**2)
        k = np.flatnonzero(near)
        wk = np.exp(-0.5 * q[k])
        W[k] += wk
        R[k] += wk * vals[i]
        weights.append((k, wk))
    r0 = float(vals.mean()) if len(vals) else 0.0
    alpha = 1.0 - np.exp(-((W / sigma_w) ** 2))
    mean = alpha * np.divide(R, W, out=np.zeros_like(R), where=W > 0) + (1 - alpha) * r0
    V = np.zeros(n_cells)
    for i, (k, wk) in enumerate(weights):
        cell_of_sample = grid.cell_of(pts[i : i + 1])[0]
        resid = vals[i] - mean.reshape(grid.shape)[tuple(np.clip(cell_of_sample, 0, np.array(grid.shape) - 1))]
        V[k] += wk * resid**2
    v0 = float(np.var(vals)) if len(vals) else 0.0
    var = alpha * np.divide(V, W, out=np.zeros_like(V), where=W > 0) + (1 - alpha) * v0
    return mean.reshape(grid.shape), var.reshape(grid.shape), alpha.reshape(grid.shape)
