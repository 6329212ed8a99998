"""Lid-driven cavity validation against Ghia, Ghia & Shin (1982), J. Comput. Phys. 48, 387-411.

A unit square cavity with its lid (y = 1) moving at speed 1 in +x; Re = 1 / nu. Ghia et al.
tabulate u on the vertical centreline x = 0.5 at 17 heights (their Table I).
"""

from __future__ import annotations

import math

import numpy as np

from smelldiff.flow.navier_stokes import FLUID, WALL, FlowDomain, SteadyNavierStokes

GHIA_Y = np.array([1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
                   0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547, 0.0000])
GHIA_U = {
    100: np.array([1.00000, 0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581,
                   -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717, 0.00000]),
    400: np.array([1.00000, 0.75837, 0.68439, 0.61756, 0.55892, 0.29093, 0.16256, 0.02135, -0.11477,
                   -0.17119, -0.32726, -0.24299, -0.14612, -0.10338, -0.09266, -0.08186, 0.00000]),
    1000: np.array([1.00000, 0.65928, 0.57492, 0.51117, 0.46604, 0.33304, 0.18719, 0.05702, -0.06080,
                    -0.10648, -0.27805, -0.38289, -0.29730, -0.22220, -0.20196, -0.18109, 0.00000]),
}


def cavity_domain(n: int) -> FlowDomain:
    """Unit cavity with ``n`` x ``n`` cells and a lid moving at +1 along the top wall."""
    if n < 4 or n % 2:
        raise ValueError(f"cavity grid n must be an even integer >= 4 (x = 0.5 is then a face line), got {n}")
    kind = np.full((n + 2, n + 2), WALL, dtype=np.int8)
    kind[1:-1, 1:-1] = FLUID
    wall_u = np.zeros(kind.shape)
    wall_u[-1, :] = 1.0
    return FlowDomain(kind, wall_u, np.zeros(kind.shape), np.zeros(kind.shape + (2,), dtype=np.int64), 1.0 / n)


MAX_RE = 1e4
MIN_RE = 1e-2  # below, the viscous operator's scale (1 / Re) swamps the lid's forcing in float64
MAX_N = 512


def cavity_centreline(re: float, n: int = 128, tol: float = 1e-9, max_newton: int = 30) -> dict:
    """Solve the cavity at Reynolds number ``re`` and sample u on x = 0.5 at Ghia's heights.

    Returns
    -------
    dict
        {"re", "n", "y": [...], "u": [...], "newton_residuals": [...]} and, for Re Ghia tabulated,
        "u_ghia" and "max_abs_error".
    """
    if not (math.isfinite(re) and MIN_RE <= re <= MAX_RE):
        raise ValueError(f"Reynolds number must be a finite number in [{MIN_RE:g}, {MAX_RE:g}], got {re} (steady "
                         "laminar cavity flow; Ghia et al. tabulate up to 10,000)")
    if not 8 <= n <= MAX_N:
        raise ValueError(f"grid size n must be between 8 and {MAX_N}, got {n}")
    solution = SteadyNavierStokes(cavity_domain(n)).solve(nu=1.0 / re, tol=tol, max_newton=max_newton)
    h = 1.0 / n
    column = solution.u[:, n // 2 + 1]  # u faces on x = 0.5, padded rows 0..n+1
    y_nodes = np.concatenate([[0.0], (np.arange(n) + 0.5) * h, [1.0]])
    u_nodes = np.concatenate([[0.0], column[1:-1], [1.0]])  # no slip at y = 0, lid at y = 1
    u = np.interp(GHIA_Y, y_nodes, u_nodes)
    out = {"re": float(re), "n": n, "y": GHIA_Y.tolist(), "u": u.round(6).tolist(),
           "newton_residuals": solution.history}
    if int(re) == re and int(re) in GHIA_U:
        ref = GHIA_U[int(re)]
        out["u_ghia"] = ref.tolist()
        out["max_abs_error"] = float(np.abs(u - ref).max())
    return out
