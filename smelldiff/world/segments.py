"""Continuous segment validity against an occupancy grid (supercover traversal).

Every cell whose *closed* square meets the segment is visited, column by column: for each
column the segment crosses, the exact y-range of the segment inside that column gives the rows
it touches. A segment through a cell corner therefore visits both side cells, and a segment
running along a grid line visits the cells on both sides. Plain Bresenham would skip cells.

Boundaries are widened by ``EPS`` so that float round-off can only make the checker stricter:
it never accepts a segment that touches an occupied cell, and it disagrees with the exact test
only for segments within about ``EPS`` of an occupied square.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from smelldiff.world.grid import Grid

EPS = 1e-10  # m


@numba.njit(cache=True)
def _columns(nx, r, x0, x1, eps):
    """First and last column whose closed x-range meets [min(x0, x1), max(x0, x1)]."""
    ix_lo = max(0, int(math.floor((min(x0, x1) - eps) / r)))
    ix_hi = min(nx - 1, int(math.floor((max(x0, x1) + eps) / r)))
    return ix_lo, ix_hi


@numba.njit(cache=True)
def _rows_in_column(ix, ny, r, x0, y0, x1, y1, eps):
    """First and last row whose closed squares in column ``ix`` the segment meets."""
    ya_seg = min(y0, y1)
    yb_seg = max(y0, y1)
    if x1 == x0:
        ylo = ya_seg
        yhi = yb_seg
    else:
        slope = (y1 - y0) / (x1 - x0)
        cxa = max(min(x0, x1), ix * r - eps)
        cxb = min(max(x0, x1), (ix + 1) * r + eps)
        ya = y0 + (cxa - x0) * slope
        yb = y0 + (cxb - x0) * slope
        ylo = max(min(ya, yb), ya_seg)
        yhi = min(max(ya, yb), yb_seg)
    iy_lo = max(0, int(math.floor((ylo - eps) / r)))
    iy_hi = min(ny - 1, int(math.floor((yhi + eps) / r)))
    return iy_lo, iy_hi


@numba.njit(cache=True)
def segment_blocked(occ, r, x0, y0, x1, y1, eps):
    """Compiled core (callable from other numba code): True when the segment meets an occupied
    cell or leaves the grid. ``occ`` (ny, nx) bool, ``r`` cell size, coordinates in m."""
    ny, nx = occ.shape
    if (
        min(x0, x1) < -eps
        or max(x0, x1) > nx * r + eps
        or min(y0, y1) < -eps
        or max(y0, y1) > ny * r + eps
    ):
        return True  # leaves the grid: treated as a collision with the outer wall
    ix_lo, ix_hi = _columns(nx, r, x0, x1, eps)
    for ix in range(ix_lo, ix_hi + 1):
        iy_lo, iy_hi = _rows_in_column(ix, ny, r, x0, y0, x1, y1, eps)
        for iy in range(iy_lo, iy_hi + 1):
            if occ[iy, ix]:
                return True
    return False


@numba.njit(cache=True)
def _segments_valid(occ, r, starts, ends, eps):
    out = np.empty(starts.shape[0], dtype=np.bool_)
    for i in range(starts.shape[0]):
        out[i] = not segment_blocked(occ, r, starts[i, 0], starts[i, 1], ends[i, 0], ends[i, 1], eps)
    return out


def segments_valid(occ: np.ndarray, resolution: float, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Validity of many segments.

    Parameters
    ----------
    occ
        (ny, nx) bool occupancy (usually the inflated one).
    resolution
        Cell size in m.
    starts, ends
        (N, 2) segment endpoints in m.

    Returns
    -------
    np.ndarray
        (N,) bool, True when no closed cell square the segment meets is occupied and the
        segment stays inside the grid.
    """
    starts = np.ascontiguousarray(np.atleast_2d(starts), dtype=np.float64)
    ends = np.ascontiguousarray(np.atleast_2d(ends), dtype=np.float64)
    if starts.shape != ends.shape or starts.shape[-1] != 2:
        raise ValueError(f"segment endpoints must both be (N, 2), got {starts.shape} and {ends.shape}")
    return _segments_valid(np.ascontiguousarray(occ, dtype=np.bool_), float(resolution), starts, ends, EPS)


def segment_valid(occ: np.ndarray, resolution: float, start, end) -> bool:
    """Validity of one segment ``start -> end`` (each [x, y] in m)."""
    return bool(segments_valid(occ, resolution, np.asarray([start]), np.asarray([end]))[0])


def path_segment_validity(occ: np.ndarray, resolution: float, path: np.ndarray) -> np.ndarray:
    """Per-segment validity of a polyline ``path`` (K, 2) in m -> (K - 1,) bool."""
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 1:
        raise ValueError(f"path must be (K, 2) with K >= 1, got {path.shape}")
    if len(path) == 1:
        return segments_valid(occ, resolution, path, path)
    return segments_valid(occ, resolution, path[:-1], path[1:])


def path_valid(occ: np.ndarray, resolution: float, path: np.ndarray) -> bool:
    """A path is valid when every one of its segments is."""
    return bool(path_segment_validity(occ, resolution, path).all())


def grid_line_of_sight(occ: np.ndarray, resolution: float, start, end, spacing: float | None = None) -> bool:
    """The deployed grid line-of-sight test: sample the segment every ``spacing`` m (default half
    a cell) and check the cell under each sample. It can miss corner clips that the continuous
    checker catches; the paper reports repairs by both tests."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    step = 0.5 * resolution if spacing is None else spacing
    n = max(1, int(np.ceil(np.linalg.norm(end - start) / step)))
    pts = start + np.linspace(0.0, 1.0, n + 1)[:, None] * (end - start)
    grid = Grid(resolution, occ.shape)
    idx = grid.cell_of(pts)
    if not (grid.inside(pts).all() and grid.index_in_range(idx).all()):
        return False
    return not bool(np.asarray(occ)[idx[:, 0], idx[:, 1]].any())
