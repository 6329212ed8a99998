"""Potential flow through a room: the wall-respecting form of a uniform wind.

Irrotational, incompressible flow u = grad phi with div u = 0 (Laplace's equation), on the same
padded MAC grid as the built-in solver (:func:`smelldiff.flow.room_flow.room_domain`): the inlets
blow in at the given speed (a fixed normal flux), outlets are open (phi = 0 one cell beyond the
last free cell), and every wall and obstacle face carries no flux, so the normal velocity on
walls is exactly zero and mass is conserved cell by cell. No wakes and no jets (no viscosity):
the wind of an open arena that turns around walls instead of blowing through them. One sparse
solve; free pockets that no outlet reaches are still air (0 m/s).
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage, sparse
from scipy.sparse import linalg as splinalg

from smelldiff.flow.navier_stokes import FLUID, OUTLET, FlowDomain, SteadySolution


def solve_potential_flow(domain: FlowDomain, speed: float) -> SteadySolution:
    """Face velocities of the potential flow in ``domain`` whose inlet cells (``wall_u``, ``wall_v``)
    blow at their stored velocities (``speed`` m/s only names the solution's scale in errors).

    Returns a :class:`SteadySolution` with u (nyp, nxp + 1), v (nyp + 1, nxp) face velocities (m/s)
    and the potential phi (m^2/s) in place of the pressure."""
    kind, h = domain.kind, domain.h
    fluid = kind == FLUID
    labels, _ = ndimage.label(fluid)
    reach = np.unique(labels[ndimage.binary_dilation(kind == OUTLET) & fluid])
    active = fluid & np.isin(labels, reach[reach > 0])
    if not active.any():
        raise ValueError(f"potential flow at {speed} m/s: no free cell connects to an outlet")
    index = -np.ones(kind.shape, dtype=np.int64)
    index[active] = np.arange(int(active.sum()))
    n = int(active.sum())
    diag = np.zeros(n)
    rhs = np.zeros(n)
    rows, cols = [], []
    # faces along x: between (j, i) and (j, i + 1); along y: between (j, i) and (j + 1, i)
    for axis, wall_vel in ((1, domain.wall_u), (0, domain.wall_v)):
        a = (slice(None), slice(0, -1)) if axis == 1 else (slice(0, -1), slice(None))
        b = (slice(None), slice(1, None)) if axis == 1 else (slice(1, None), slice(None))
        ia, ib = index[a], index[b]
        both = (ia >= 0) & (ib >= 0)
        np.add.at(diag, ia[both], 1.0)
        np.add.at(diag, ib[both], 1.0)
        rows += [ia[both], ib[both]]
        cols += [ib[both], ia[both]]
        for fl, other, side_vel, sign in ((ia, kind[b], wall_vel[b], 1.0), (ib, kind[a], wall_vel[a], -1.0)):
            # sign: +1 when the neighbour lies in the + direction of the fluid cell
            to_outlet = (fl >= 0) & (other == OUTLET)
            np.add.at(diag, fl[to_outlet], 1.0)  # phi = 0 in the outlet cell
            inflow = (fl >= 0) & (other != FLUID) & (other != OUTLET) & (side_vel != 0)
            # outward flux of the fluid cell through this face is sign * wall velocity * h; move to rhs
            np.add.at(rhs, fl[inflow], sign * side_vel[inflow] * h)
    # sum_n (phi_n - phi_c) - sum_outlet phi_c + inflow = 0  ->  (D - offdiag) phi = inflow
    matrix = sparse.csr_matrix((np.concatenate([diag, -np.ones(sum(len(r) for r in rows))]),
                                (np.concatenate([np.arange(n), *rows]), np.concatenate([np.arange(n), *cols]))),
                               shape=(n, n))
    phi_cells = splinalg.spsolve(matrix.tocsc(), rhs)
    phi = np.zeros(kind.shape)
    phi[active] = phi_cells
    nyp, nxp = kind.shape
    u = np.zeros((nyp, nxp + 1))
    v = np.zeros((nyp + 1, nxp))
    for face, axis, wall_vel in ((u, 1, domain.wall_u), (v, 0, domain.wall_v)):
        a = (slice(None), slice(0, -1)) if axis == 1 else (slice(0, -1), slice(None))
        b = (slice(None), slice(1, None)) if axis == 1 else (slice(1, None), slice(None))
        inner = (slice(None), slice(1, -1)) if axis == 1 else (slice(1, -1), slice(None))
        ka, kb = kind[a], kind[b]
        act_a, act_b = active[a], active[b]
        val = np.zeros(ka.shape)
        both = act_a & act_b
        val[both] = (phi[b][both] - phi[a][both]) / h
        out_b = act_a & (kb == OUTLET)
        val[out_b] = -phi[a][out_b] / h
        out_a = act_b & (ka == OUTLET)
        val[out_a] = phi[b][out_a] / h
        in_b = act_a & (kb != FLUID) & (kb != OUTLET)
        val[in_b] = wall_vel[b][in_b]
        in_a = act_b & (ka != FLUID) & (ka != OUTLET)
        val[in_a] = wall_vel[a][in_a]
        face[inner] = val
    return SteadySolution(u, v, phi, [])
