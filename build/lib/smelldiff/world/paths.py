"""Polyline paths: length and the common arc-length sampler used by every path metric."""

from __future__ import annotations

import numpy as np

PAPER_SAMPLE_SPACING = 0.05  # m; the paper's common arc-length sample spacing


def path_length(path: np.ndarray) -> float:
    """Sum of segment lengths of a polyline (K, d) in m."""
    path = np.asarray(path, dtype=float)
    if len(path) < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(path, axis=0), axis=-1).sum())


def sample_path(path: np.ndarray, spacing: float = PAPER_SAMPLE_SPACING) -> np.ndarray:
    """Points every ``spacing`` m of arc length from the first waypoint, plus the last endpoint.

    Parameters
    ----------
    path
        (K, d) waypoints in m, K >= 1.
    spacing
        Arc-length step in m (paper: 0.05 m).

    Returns
    -------
    np.ndarray
        (N, d) samples; the first is ``path[0]`` and the last is ``path[-1]``.
    """
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or len(path) < 1:
        raise ValueError(f"path must be (K, d) with K >= 1, got shape {path.shape}")
    if spacing <= 0:
        raise ValueError(f"spacing must be > 0 m, got {spacing}")
    seg = np.linalg.norm(np.diff(path, axis=0), axis=-1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    total = cum[-1]
    if total == 0.0:  # (numerically) a single point
        return path[:1].copy() if np.array_equal(path[0], path[-1]) else path[[0, -1]].copy()
    s = np.arange(0.0, total, spacing)
    if total - s[-1] > 1e-12 or len(s) == 1:
        s = np.append(s, total)
    else:
        s[-1] = total
    # Each arc length falls in the last segment whose start is <= s (zero-length segments skipped).
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.where(seg[k] > 0, (s - cum[k]) / seg[k], 0.0)
    out = path[k] + frac[:, None] * (path[k + 1] - path[k])
    out[0], out[-1] = path[0], path[-1]
    return out
