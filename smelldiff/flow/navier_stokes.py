"""Steady incompressible Navier-Stokes on a staggered (MAC) grid, solved by Newton's method.

Discretisation
--------------
The domain is the grid padded by one ring of ghost cells. Cells are FLUID, WALL (obstacles,
room walls, inlets and moving lids: a wall carries a velocity) or OUTLET. Velocities live on
cell faces (u on x-faces, v on y-faces), pressure at cell centres. Momentum uses the
conservative form with second-order central interpolation,

    d(uu)/dx + d(uv)/dy + dp/dx - nu * lap(u) = 0   (and likewise for v),   div(u) = 0,

with kinematic pressure p (m^2/s^2) and a constant effective viscosity nu (m^2/s). Boundary rows:
a face between fluid and wall takes the wall's normal velocity (no penetration / inflow); a
ghost face just behind a wall mirrors its fluid neighbour so that the tangential velocity at
the wall equals the wall's (no slip, moving lid); at an outlet the ghost pressure is 0 and ghost
velocities copy their inward neighbour (zero normal gradient). Without an outlet one continuity
row is replaced by p = 0 to fix the pressure level.

Solution
--------
The discrete residual is R(X) = A X + Q(X) - b with A linear, Q the quadratic advection term
written as products of sparse interpolation operators, so the exact Jacobian is assembled as
A + dQ. Newton steps (sparse LU via SuperLU) with backtracking, optionally after a continuation
in viscosity, run until the scaled residual falls below the tolerance; the residual history is
kept and a failure raises :class:`FlowSolverError` with that history.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import sparse
from scipy.sparse import linalg as splinalg

FLUID, WALL, OUTLET = 0, 1, 2


class FlowSolverError(RuntimeError):
    """Non-convergence or divergence of the flow solver; the message shows the residual history."""

    def __init__(self, message: str, history: list[float]):
        tail = ", ".join(f"{r:.3e}" for r in history[-12:])
        super().__init__(f"{message}; residual history (last {min(12, len(history))}): [{tail}]")
        self.history = history


@dataclass
class FlowDomain:
    """Cell kinds and boundary data on the padded grid, shape (ny + 2, nx + 2).

    kind : FLUID / WALL / OUTLET per cell
    wall_u, wall_v : velocity (m/s) of wall cells (inflow velocity at inlets, lid speed)
    outlet_normal : (ny + 2, nx + 2, 2) inward unit normal (di, dj) of outlet cells, as ints
    h : cell size in m
    """

    kind: np.ndarray
    wall_u: np.ndarray
    wall_v: np.ndarray
    outlet_normal: np.ndarray
    h: float

    @property
    def shape(self) -> tuple[int, int]:
        return self.kind.shape


@dataclass
class SteadySolution:
    """Face velocities u (nyp, nxp + 1), v (nyp + 1, nxp) and cell pressure p (nyp, nxp) on the
    padded grid, with the scaled residual after each Newton step."""

    u: np.ndarray
    v: np.ndarray
    p: np.ndarray
    history: list[float] = field(default_factory=list)

    def cell_velocity(self) -> np.ndarray:
        """Velocity at the centres of the unpadded cells, (ny, nx, 2) in m/s."""
        uc = 0.5 * (self.u[1:-1, 1:-2] + self.u[1:-1, 2:-1])
        vc = 0.5 * (self.v[1:-2, 1:-1] + self.v[2:-1, 1:-1])
        return np.stack([uc, vc], axis=-1)


OUTSIDE = 3  # beyond the padded grid (only used while classifying faces)
RETRY_CONTINUATION = 1.25  # viscosity ratio between continuation stages when a solve is repeated


class _Layout:
    """Flat indices of the unknowns X = [u faces, v faces, p cells] on the padded grid."""

    def __init__(self, shape: tuple[int, int]):
        self.ny, self.nx = shape
        self.n_u = self.ny * (self.nx + 1)
        self.n_v = (self.ny + 1) * self.nx
        self.n = self.n_u + self.n_v + self.ny * self.nx

    def u(self, j, i):
        return j * (self.nx + 1) + i

    def v(self, j, i):
        return self.n_u + j * self.nx + i

    def p(self, j, i):
        return self.n_u + self.n_v + j * self.nx + i

    def split(self, x: np.ndarray):
        u = x[: self.n_u].reshape(self.ny, self.nx + 1)
        v = x[self.n_u : self.n_u + self.n_v].reshape(self.ny + 1, self.nx)
        p = x[self.n_u + self.n_v :].reshape(self.ny, self.nx)
        return u, v, p


class _Triplets:
    """Accumulates (row, col, value) entries of a sparse matrix."""

    def __init__(self):
        self.rows, self.cols, self.vals = [], [], []

    def add(self, rows, cols, vals):
        rows = np.asarray(rows).ravel()
        self.rows.append(rows)
        self.cols.append(np.asarray(cols).ravel())
        self.vals.append(np.broadcast_to(np.asarray(vals, dtype=float), rows.shape).ravel())

    def matrix(self, n_rows: int, n_cols: int) -> sparse.csr_matrix:
        if not self.rows:
            return sparse.csr_matrix((n_rows, n_cols))
        return sparse.csr_matrix(
            (np.concatenate(self.vals), (np.concatenate(self.rows), np.concatenate(self.cols))),
            shape=(n_rows, n_cols),
        )


def _average(n_cols: int, a: np.ndarray, b: np.ndarray) -> sparse.csr_matrix:
    """(len(a), n_cols) operator returning 0.5 (X[a] + X[b]) per row."""
    t = _Triplets()
    k = np.arange(len(a))
    t.add(k, a, 0.5)
    t.add(k, b, 0.5)
    return t.matrix(len(a), n_cols)


@dataclass
class _Products:
    """Q(X) = E @ sum_k s_k (A_k X) * (B_k X) for the advection terms of one velocity component."""

    embed: sparse.csr_matrix  # (n, n_rows)
    terms: list[tuple[float, sparse.csr_matrix, sparse.csr_matrix]]

    def value(self, x):
        q = sum(s * (a @ x) * (b @ x) for s, a, b in self.terms)
        return self.embed @ q

    def jacobian(self, x):
        jac = sum(s * (sparse.diags(b @ x) @ a + sparse.diags(a @ x) @ b) for s, a, b in self.terms)
        return self.embed @ jac


class SteadyNavierStokes:
    """The discrete steady problem on a :class:`FlowDomain` (see the module docstring)."""

    def __init__(self, domain: FlowDomain):
        self.domain = domain
        self.layout = L = _Layout(domain.shape)  # noqa: E741 (L reads as the layout)
        kind = domain.kind
        ny, nx = kind.shape
        ext = np.pad(kind, 1, constant_values=OUTSIDE)
        normal = domain.outlet_normal
        h = domain.h
        lin = _Triplets()
        self.b = np.zeros(L.n)
        self.has_outlet = bool((kind == OUTLET).any())

        # ---- u faces: face (j, i) lies between cells (j, i - 1) and (j, i)
        ju, iu = np.meshgrid(np.arange(ny), np.arange(nx + 1), indexing="ij")
        left, right = ext[ju + 1, iu], ext[ju + 1, iu + 1]
        mom_u = ((left == FLUID) & (right != WALL) & (right != OUTSIDE)) | (
            (right == FLUID) & (left != WALL) & (left != OUTSIDE))
        self._boundary_rows(lin, "u", left, right, mom_u, ju, iu, kind, normal)
        # ---- v faces: face (j, i) lies between cells (j - 1, i) and (j, i)
        jv, iv = np.meshgrid(np.arange(ny + 1), np.arange(nx), indexing="ij")
        below, above = ext[jv, iv + 1], ext[jv + 1, iv + 1]
        mom_v = ((below == FLUID) & (above != WALL) & (above != OUTSIDE)) | (
            (above == FLUID) & (below != WALL) & (below != OUTSIDE))
        self._boundary_rows(lin, "v", below, above, mom_v, jv, iv, kind, normal)

        # ---- momentum rows
        fj, fi = np.nonzero(mom_u)
        rows = L.u(fj, fi)
        lin.add(rows, L.p(fj, fi), 1.0 / h)
        lin.add(rows, L.p(fj, fi - 1), -1.0 / h)
        self._lap_rows_u = (rows, [L.u(fj, fi + 1), L.u(fj, fi - 1), L.u(fj + 1, fi), L.u(fj - 1, fi)])
        n = L.n
        self.q_u = _Products(
            sparse.csr_matrix((np.ones(len(rows)), (rows, np.arange(len(rows)))), shape=(n, len(rows))),
            [(1.0 / h, _average(n, L.u(fj, fi), L.u(fj, fi + 1)), _average(n, L.u(fj, fi), L.u(fj, fi + 1))),
             (-1.0 / h, _average(n, L.u(fj, fi - 1), L.u(fj, fi)), _average(n, L.u(fj, fi - 1), L.u(fj, fi))),
             (1.0 / h, _average(n, L.u(fj, fi), L.u(fj + 1, fi)), _average(n, L.v(fj + 1, fi - 1), L.v(fj + 1, fi))),
             (-1.0 / h, _average(n, L.u(fj - 1, fi), L.u(fj, fi)), _average(n, L.v(fj, fi - 1), L.v(fj, fi)))],
        )
        fj, fi = np.nonzero(mom_v)
        rows = L.v(fj, fi)
        lin.add(rows, L.p(fj, fi), 1.0 / h)
        lin.add(rows, L.p(fj - 1, fi), -1.0 / h)
        self._lap_rows_v = (rows, [L.v(fj, fi + 1), L.v(fj, fi - 1), L.v(fj + 1, fi), L.v(fj - 1, fi)])
        self.q_v = _Products(
            sparse.csr_matrix((np.ones(len(rows)), (rows, np.arange(len(rows)))), shape=(n, len(rows))),
            [(1.0 / h, _average(n, L.u(fj - 1, fi + 1), L.u(fj, fi + 1)), _average(n, L.v(fj, fi), L.v(fj, fi + 1))),
             (-1.0 / h, _average(n, L.u(fj - 1, fi), L.u(fj, fi)), _average(n, L.v(fj, fi - 1), L.v(fj, fi))),
             (1.0 / h, _average(n, L.v(fj, fi), L.v(fj + 1, fi)), _average(n, L.v(fj, fi), L.v(fj + 1, fi))),
             (-1.0 / h, _average(n, L.v(fj - 1, fi), L.v(fj, fi)), _average(n, L.v(fj - 1, fi), L.v(fj, fi)))],
        )

        # ---- pressure rows: continuity in fluid cells, p = 0 elsewhere (outlet ghosts included)
        fj, fi = np.nonzero(kind == FLUID)
        rows = L.p(fj, fi)
        if not self.has_outlet:  # fix the pressure level at the first fluid cell
            lin.add(rows[:1], rows[:1], 1.0)
            fj, fi, rows = fj[1:], fi[1:], rows[1:]
        for col, sign in ((L.u(fj, fi + 1), 1.0), (L.u(fj, fi), -1.0), (L.v(fj + 1, fi), 1.0), (L.v(fj, fi), -1.0)):
            lin.add(rows, col, sign / h)
        self.continuity_rows = rows
        fj, fi = np.nonzero(kind != FLUID)
        lin.add(L.p(fj, fi), L.p(fj, fi), 1.0)
        self._linear_base = lin
        self.momentum_rows = np.concatenate([self._lap_rows_u[0], self._lap_rows_v[0]])

    def _boundary_rows(self, lin, comp, a, b, mom, jj, ii, kind, normal):
        """Rows of every face that is not a momentum face (comp 'u': a = left, b = right)."""
        L = self.layout
        index = L.u if comp == "u" else L.v
        wall_vel = self.domain.wall_u if comp == "u" else self.domain.wall_v
        ny, nx = kind.shape

        def cell(j, i, side):  # cell on side 0 (a) or 1 (b) of face (j, i) in padded coords
            if comp == "u":
                return j, i - 1 + side
            return j - 1 + side, i

        def value_of(kind_a, kind_b, j, i):  # wall velocity of the wall cell(s) on either side
            out = np.zeros(len(j))
            count = np.zeros(len(j))
            for side, k in ((0, kind_a), (1, kind_b)):
                cj, ci = cell(j, i, side)
                inside = (cj >= 0) & (cj < ny) & (ci >= 0) & (ci < nx) & (k == WALL)
                out[inside] += wall_vel[cj[inside], ci[inside]]
                count[inside] += 1
            return out / np.maximum(count, 1)

        fixed = ~mom
        # no penetration / inflow: a face between fluid and wall
        normal_wall = fixed & (((a == FLUID) & (b == WALL)) | ((a == WALL) & (b == FLUID)))
        j, i = jj[normal_wall], ii[normal_wall]
        rows = index(j, i)
        lin.add(rows, rows, 1.0)
        self.b[rows] = value_of(a[normal_wall], b[normal_wall], j, i)
        ghost = fixed & ~normal_wall
        # outlet ghosts: zero normal gradient, copy the inward neighbour face
        outlet_ghost = ghost & ((a == OUTLET) | (b == OUTLET))
        j, i = jj[outlet_ghost], ii[outlet_ghost]
        side = np.where(a[outlet_ghost] == OUTLET, 0, 1)
        cj, ci = cell(j, i, side)
        src_j = j + normal[cj, ci, 1]
        src_i = i + normal[cj, ci, 0]
        rows = index(j, i)
        lin.add(rows, rows, 1.0)
        lin.add(rows, index(src_j, src_i), -1.0)
        # wall ghosts: mirror a tangential momentum neighbour (no slip at the wall surface)
        rest = ghost & ~outlet_ghost
        shape = mom.shape
        tangential = [(1, 0), (-1, 0)] if comp == "u" else [(0, 1), (0, -1)]
        mirrored = np.zeros(shape, dtype=bool)
        for dj, di in tangential:
            nj, ni = jj + dj, ii + di
            ok = rest & ~mirrored & (nj >= 0) & (nj < shape[0]) & (ni >= 0) & (ni < shape[1])
            ok[ok] = mom[nj[ok], ni[ok]]
            j, i = jj[ok], ii[ok]
            rows = index(j, i)
            lin.add(rows, rows, 1.0)
            lin.add(rows, index(j + dj, i + di), 1.0)
            self.b[rows] = 2.0 * value_of(a[ok], b[ok], j, i)
            mirrored |= ok
        unused = rest & ~mirrored
        rows = index(jj[unused], ii[unused])
        lin.add(rows, rows, 1.0)

    def linear_operator(self, nu: float) -> sparse.csr_matrix:
        """A(nu): every linear row, with the viscous term -nu * lap at the momentum rows."""
        L, h = self.layout, self.domain.h
        lap = _Triplets()
        for rows, neighbours in (self._lap_rows_u, self._lap_rows_v):
            lap.add(rows, rows, 4.0 * nu / h**2)
            for nb in neighbours:
                lap.add(rows, nb, -nu / h**2)
        base = self._linear_base.matrix(L.n, L.n)
        return (base + lap.matrix(L.n, L.n)).tocsr()

    def residual(self, a: sparse.csr_matrix, x: np.ndarray) -> np.ndarray:
        return a @ x + self.q_u.value(x) + self.q_v.value(x) - self.b

    def jacobian(self, a: sparse.csr_matrix, x: np.ndarray) -> sparse.csc_matrix:
        return (a + self.q_u.jacobian(x) + self.q_v.jacobian(x)).tocsc()

    def residual_norm(self, r: np.ndarray, u_ref: float, l_ref: float) -> float:
        """Dimensionless max residual: momentum rows x L/U^2, continuity x L/U, the rest / U."""
        mom = np.abs(r[self.momentum_rows]).max(initial=0.0) * l_ref / u_ref**2
        cont = np.abs(r[self.continuity_rows]).max(initial=0.0) * l_ref / u_ref
        other = np.ones(len(r), dtype=bool)
        other[self.momentum_rows] = False
        other[self.continuity_rows] = False
        bc = np.abs(r[other]).max(initial=0.0) / u_ref
        return float(max(mom, cont, bc))

    def solve(self, nu: float, tol: float, max_newton: int, re_start: float = 100.0,
              continuation_factor: float = 2.0) -> SteadySolution:
        """Newton's method from the Stokes solution (to dimensionless residual ``tol``, at most
        ``max_newton`` steps per stage), with viscosity continuation when the domain
        Reynolds number U L / nu exceeds ``re_start``. If a stage's Newton basin is missed, the
        solve is repeated once with stages ``RETRY_CONTINUATION`` apart and twice the Newton steps
        (halving the viscosity per stage is too coarse for some geometries).
        """
        try:
            return self._solve(nu, tol, max_newton, re_start, continuation_factor)
        except FlowSolverError:
            if continuation_factor <= RETRY_CONTINUATION:
                raise
            return self._solve(nu, tol, 2 * max_newton, re_start, RETRY_CONTINUATION)

    def _solve(self, nu: float, tol: float, max_newton: int, re_start: float,
               continuation_factor: float) -> SteadySolution:
        """One continuation run (see :meth:`solve`).

        Parameters
        ----------
        nu
            Effective kinematic viscosity in m^2/s.
        tol
            Stop when the dimensionless residual (see :meth:`residual_norm`) is below this.
        max_newton
            Newton steps allowed per continuation stage.
        """
        if nu <= 0:
            raise ValueError(f"viscosity must be > 0 m^2/s, got {nu}")
        d = self.domain
        u_ref = float(max(np.abs(d.wall_u).max(), np.abs(d.wall_v).max()))
        if u_ref <= 0:
            raise ValueError("the flow has no driving velocity (no inflow, no moving wall)")
        l_ref = d.h * max(d.shape)
        nu_start = max(nu, u_ref * l_ref / re_start)
        stages = [nu]
        while stages[-1] * continuation_factor < nu_start:
            stages.append(stages[-1] * continuation_factor)
        stages = stages[::-1]
        history: list[float] = []
        x = splinalg.spsolve(self.linear_operator(stages[0]).tocsc(), self.b)  # Stokes flow
        for stage_nu in stages:
            a = self.linear_operator(stage_nu)
            r = self.residual(a, x)
            norm = self.residual_norm(r, u_ref, l_ref)
            history.append(norm)
            for _ in range(max_newton):
                if norm < tol:
                    break
                step = splinalg.spsolve(self.jacobian(a, x), -r)
                if not np.all(np.isfinite(step)):
                    raise FlowSolverError("Newton step is not finite (singular Jacobian)", history)
                lam = 1.0
                while True:
                    trial = x + lam * step
                    r_trial = self.residual(a, trial)
                    trial_norm = self.residual_norm(r_trial, u_ref, l_ref)
                    if np.isfinite(trial_norm) and trial_norm < norm:
                        break
                    lam *= 0.5
                    if lam < 1e-3:
                        raise FlowSolverError(
                            f"Newton failed to reduce the residual at nu = {stage_nu:.3g} m^2/s", history)
                x, r, norm = trial, r_trial, trial_norm
                history.append(norm)
            else:
                if norm >= tol:
                    raise FlowSolverError(
                        f"no convergence to {tol:g} in {max_newton} Newton steps at nu = {stage_nu:.3g}", history)
        u, v, p = self.layout.split(x)
        return SteadySolution(u.copy(), v.copy(), p.copy(), history)
