"""Greedy line-of-sight shortcutting of a waypoint path."""

from __future__ import annotations

import numba
import numpy as np

from smelldiff.world.segments import EPS, grid_line_of_sight, segment_blocked

NO_CLEARANCE = np.zeros((1, 1))  # the clearance argument of a plain shortcut (not read)


@numba.njit(cache=True)
def _segment_clearance(clearance, r, x0, y0, x1, y1):
    """Smallest ``clearance`` at the cells of points every quarter cell along a segment."""
    ny, nx = clearance.shape
    n = int(np.ceil(np.hypot(x1 - x0, y1 - y0) / (0.25 * r))) + 1
    low = np.inf
    for k in range(n + 1):
        u = k / n
        i = min(max(int(np.floor((y0 + u * (y1 - y0)) / r)), 0), ny - 1)
        j = min(max(int(np.floor((x0 + u * (x1 - x0)) / r)), 0), nx - 1)
        low = min(low, clearance[i, j])
    return low


@numba.njit(cache=True)
def _shortcut_continuous(occ, clearance, r, path, floor, eps):
    """Indices of the waypoints kept. With ``floor`` > -inf, a shortcut must also keep a clearance
    of at least the smallest of ``floor`` and the clearance at the waypoints it skips and joins."""
    n = path.shape[0]
    keeping = floor > -np.inf
    at = np.empty(n)  # clearance at each waypoint's cell
    if keeping:
        for k in range(n):
            at[k] = _segment_clearance(clearance, r, path[k, 0], path[k, 1], path[k, 0], path[k, 1])
    keep = [0]
    anchor = 0
    lowest = min(at[0], at[1], floor) if keeping else floor
    for j in range(1, n - 1):
        # extend from the anchor while the straight segment to the next waypoint stays valid
        x0, y0, x1, y1 = path[anchor, 0], path[anchor, 1], path[j + 1, 0], path[j + 1, 1]
        if keeping:
            lowest = min(lowest, at[j + 1])
        if segment_blocked(occ, r, x0, y0, x1, y1, eps) or (
                keeping and _segment_clearance(clearance, r, x0, y0, x1, y1) < lowest - 1e-9):
            keep.append(j)
            anchor = j
            if keeping:
                lowest = min(at[j], at[j + 1], floor)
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
        keep = _shortcut_continuous(np.ascontiguousarray(occ, dtype=np.bool_), NO_CLEARANCE, float(resolution), path,
                                    -np.inf, EPS)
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


def shortcut_keeping_clearance(occ: np.ndarray, resolution: float, path: np.ndarray, clearance: np.ndarray,
                               floor: float) -> np.ndarray:
    """Greedy shortcutting (continuous checker on ``occ``) that never brings the path closer to an
    obstacle than the stretch it replaces, below ``floor`` m: the shortcut from the last kept
    waypoint to waypoint j + 1 holds only if its clearance (``clearance`` (ny, nx) m, read every
    quarter cell) is at least the smallest of ``floor`` and the clearance at the waypoints it skips
    and joins. A path of cell centres that keeps ``floor`` m of clearance is shortened as freely as
    on a map inflated by ``floor``; one through a passage narrower than that is shortened only
    where it keeps the clearance it had. ``path`` (K, 2) m; returns (K', 2), first and last kept."""
    path = np.ascontiguousarray(path, dtype=np.float64)
    if len(path) <= 2:
        return path.copy()
    keep = _shortcut_continuous(np.ascontiguousarray(occ, dtype=np.bool_),
                                np.ascontiguousarray(clearance, dtype=np.float64), float(resolution), path,
                                float(floor), EPS)
    return path[keep]
