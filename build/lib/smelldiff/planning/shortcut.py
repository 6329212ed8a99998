"""Greedy line-of-sight shortcutting of a waypoint path."""

from __future__ import annotations

import numba
import numpy as np

from smelldiff.world.segments import EPS, grid_line_of_sight, segment_blocked


@numba.njit(cache=True)
def _shortcut_continuous(occ, r, path, eps):
    keep = [0]
    anchor = 0
    j = 1
    n = path.shape[0]
    while j < n - 1:
        # extend from the anchor while the straight segment to the next waypoint stays valid
        if segment_blocked(occ, r, path[anchor, 0], path[anchor, 1], path[j + 1, 0], path[j + 1, 1], eps):
            keep.append(j)
            anchor = j
        j += 1
    keep.append(n - 1)
    return np.array(keep)


def shortcut_path(occ: np.ndarray, resolution: float, path: np.ndarray, line_of_sight: str = "continuous"):
    """Drop waypoints while the line of sight from the last kept waypoint holds.

    Parameters
    ----------
    occ
        (ny, nx) inflated occupancy.
    resolution
        Cell size in m.
    path
        (K, 2) waypoints in m, consecutive ones mutually visible.
    line_of_sight
        ``continuous`` (exact supercover checker) or ``grid`` (half-cell sampling).

    Returns
    -------
    np.ndarray
        (K', 2) subset of the waypoints, first and last kept.
    """
    path = np.ascontiguousarray(path, dtype=np.float64)
    if len(path) <= 2:
        return path.copy()
    if line_of_sight == "continuous":
        keep = _shortcut_continuous(np.ascontiguousarray(occ, dtype=np.bool_), float(resolution), path, EPS)
        return path[keep]
    if line_of_sight != "grid":
        raise ValueError(f"line_of_sight must be 'continuous' or 'grid', got {line_of_sight!r}")
    keep, anchor = [0], 0
    for j in range(1, len(path) - 1):
        if not grid_line_of_sight(occ, resolution, path[anchor], path[j + 1]):
            keep.append(j)
            anchor = j
    keep.append(len(path) - 1)
    return path[keep]
