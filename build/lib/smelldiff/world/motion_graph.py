"""The 8-connected grid motion graph without corner cutting, as a sparse matrix.

A diagonal move is allowed only when both side cells are free. Edge weight = step length (m)
times the cost of the destination cell, so any per-cell cost map turns into the graph a grid
planner searches; scipy's Dijkstra on this graph is the reference the A* tests compare with.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse

# (dy, dx) moves; the first four are axis-aligned.
MOVES = np.array([(0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1)])


def motion_graph(free: np.ndarray, resolution: float, cell_cost: np.ndarray | None = None) -> sparse.csr_matrix:
    """Directed graph over the cells of ``free`` (ny, nx); node id = iy * nx + ix.

    Parameters
    ----------
    free
        (ny, nx) bool, True for traversable cells.
    resolution
        Cell size in m (axis step length; diagonal steps are sqrt(2) times longer).
    cell_cost
        (ny, nx) positive multiplier charged on entering a cell; 1 everywhere when None.

    Returns
    -------
    scipy.sparse.csr_matrix
        (ny * nx, ny * nx) edge weights in m x cost.
    """
    free = np.asarray(free, dtype=bool)
    ny, nx = free.shape
    cost = np.ones(free.shape) if cell_cost is None else np.asarray(cell_cost, dtype=float)
    iy, ix = np.nonzero(free)
    rows, cols, weights = [], [], []
    for dy, dx in MOVES:
        ty, tx = iy + dy, ix + dx
        ok = (ty >= 0) & (ty < ny) & (tx >= 0) & (tx < nx)
        ok[ok] &= free[ty[ok], tx[ok]]
        if dy and dx:  # both side cells must be free
            ok[ok] &= free[iy[ok] + dy, ix[ok]] & free[iy[ok], ix[ok] + dx]
        step = resolution * (np.sqrt(2.0) if dy and dx else 1.0)
        rows.append(iy[ok] * nx + ix[ok])
        cols.append(ty[ok] * nx + tx[ok])
        weights.append(step * cost[ty[ok], tx[ok]])
    n = ny * nx
    return sparse.csr_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    )
