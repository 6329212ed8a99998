"""Linear interpolation of grid fields at continuous world points (bilinear in 2-D,
trilinear in 3-D). Points beyond the outermost cell centres take the edge value. The same
weights serve a field (:func:`sample_linear`) or many fields at once (:func:`linear_operator`)."""

from __future__ import annotations

import itertools

import numpy as np
from scipy import sparse

from smelldiff.world.grid import Grid


def _corners(grid: Grid, points: np.ndarray):
    """Yield (index (..., ndim) int, weight (...)) for each of the 2^ndim corners around ``points``."""
    points = np.asarray(points, dtype=float)
    if points.shape[-1] != grid.ndim:
        raise ValueError(f"points must have {grid.ndim} coordinates in their last axis, got {points.shape}")
    upper = np.asarray(grid.shape, dtype=float) - 1.0
    u = np.clip(grid.continuous_index(points), 0.0, upper)
    base = np.minimum(np.floor(u).astype(np.int64), np.maximum(np.asarray(grid.shape) - 2, 0))
    frac = u - base
    for corner in itertools.product((0, 1), repeat=grid.ndim):
        offset = np.asarray(corner)
        idx = np.minimum(base + offset, np.asarray(grid.shape) - 1)
        yield idx, np.prod(np.where(offset == 1, frac, 1.0 - frac), axis=-1)


def linear_operator(grid: Grid, points: np.ndarray) -> sparse.csr_matrix:
    """(P, grid.size) sparse weights: ``operator @ field.ravel()`` samples a cell-centred field
    (C order) at ``points`` (P, ndim) m exactly as :func:`sample_linear` does."""
    points = np.asarray(points, dtype=float).reshape(-1, grid.ndim)
    rows, cols, vals = [], [], []
    for idx, weight in _corners(grid, points):
        rows.append(np.arange(len(points)))
        cols.append(np.ravel_multi_index(tuple(idx.T), grid.shape))
        vals.append(weight)
    op = sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(len(points), int(np.prod(grid.shape))))
    op.sum_duplicates()
    return op


def sample_linear(field: np.ndarray, grid: Grid, points: np.ndarray) -> np.ndarray:
    """Sample a cell-centred field at world points.

    Parameters
    ----------
    field
        Array of shape ``grid.shape + trailing`` (trailing axes, e.g. vector components, are kept).
    grid
        The grid the field lives on (2-D or 3-D).
    points
        (..., grid.ndim) world coordinates in m.

    Returns
    -------
    np.ndarray
        (..., *trailing) interpolated values.
    """
    field = np.asarray(field)
    if field.shape[: grid.ndim] != grid.shape:
        raise ValueError(f"field shape {field.shape} does not start with grid shape {grid.shape}")
    out = 0.0
    for idx, weight in _corners(grid, points):
        values = field[tuple(idx[..., a] for a in range(grid.ndim))]
        out = out + weight.reshape(weight.shape + (1,) * (values.ndim - weight.ndim)) * values
    return np.asarray(out)
