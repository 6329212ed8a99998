"""Steady mean-field dispersion: u . grad c - div(K grad c) = q, with buoyant drift.

Finite volumes on the room's 3-D grid, optionally coarsened by an integer factor (a coarse cell
is free when most of its fine cells are), upwind advection and central diffusion with a constant
K. Faces to obstacles and walls carry no flux; clean air enters through inlets; outlets are open
boundaries at c = 0 (advective outflow plus diffusion). The operator depends on (room, flow,
gas) but not on the source, so it is factorised once (SuperLU) and each source costs one
back-substitution.

``advection="upwind"`` is first order (positive and bounded), but its numerical diffusion, |u| h / 2
along each axis, is 0.01 to 0.1 m^2/s on 0.2 m cells at 0.1 to 1 m/s: 4 to 70 times the filament
model's K, so its plumes are far wider than the filaments'. ``"linear_upwind"`` (second-order
upwind on the horizontal faces: the face takes 1.5 c_U - 0.5 c_UU from the two cells upstream,
first order where the second one is not free) removes that leading error and stays linear in the
source, at the price of small undershoots behind steep fronts (a source-receptor table clips them
at 0). Vertical faces stay first order: there the buoyant drift, not the wind, carries the gas,
and the wider stencil along z costs more than it gives (reference room at 0.5 m/s, one
measurement: a back-substitution takes 2.7 times first order's with horizontal second order, 4.7
times with all three axes).

K matches the filament model's spreading: a puff whose variance grows as gamma t spreads like
diffusion with K = gamma / 2, and the position noise (std s per step dt) is a random walk with
K = s^2 / (2 dt); K = gamma / 2 + s^2 / (2 dt). A source's strength is the filament mass per
second, q = release_rate ppm_centre sigma0^3 (2 pi)^(3/2) (ppm m^3 / s), so both models give ppm
on the same scale. The buoyant drift is the filament drift at the centre concentration of a
filament of age ``drift_age`` (a representative age; the filament drift decays as it dilutes).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage, sparse
from scipy.sparse import linalg as splinalg

from smelldiff.dispersion.domain import FREE, OUTLET, DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.world.grid import Grid
from smelldiff.world.interpolation import linear_operator, sample_linear


def matched_diffusivity(config: FilamentConfig) -> float:
    """K (m^2/s) that spreads like the filament model: gamma / 2 + noise_std^2 / (2 dt)."""
    return 0.5 * config.gamma + config.noise_std**2 / (2.0 * config.dt)


def source_strength(config: FilamentConfig) -> float:
    """Filament mass released per second, ppm m^3 / s."""
    return config.release_rate * config.ppm_centre * config.sigma0**3 * (2.0 * math.pi) ** 1.5


def representative_drift(config: FilamentConfig, specific_gravity: float, age: float) -> float:
    """Buoyant vertical speed (m/s) of a filament of ``age`` s."""
    centre = config.ppm_centre * (config.sigma0**2 / (config.sigma0**2 + config.gamma * age)) ** 1.5
    return config.drift_per_ppm(specific_gravity) * centre


def _coarsen(domain: DispersionDomain, factor: int) -> tuple[Grid, np.ndarray, np.ndarray]:
    nz, ny, nx = domain.kind.shape
    if nz % factor or ny % factor or nx % factor:
        raise ValueError(f"coarsening factor {factor} does not divide the grid {domain.kind.shape}")
    shape = (nz // factor, ny // factor, nx // factor)
    blocks = lambda a: a.reshape(shape[0], factor, shape[1], factor, shape[2], factor, *a.shape[3:])  # noqa: E731
    free = blocks(domain.kind == FREE).mean(axis=(1, 3, 5)) > 0.5
    outlet = blocks(domain.kind == OUTLET).any(axis=(1, 3, 5)) & ~free
    kind = np.where(free, FREE, np.where(outlet, OUTLET, 1)).astype(np.int8)
    fine_free = (domain.kind == FREE)[..., None]
    wsum = blocks(domain.wind * fine_free).sum(axis=(1, 3, 5))
    count = blocks(fine_free).sum(axis=(1, 3, 5))
    wind = np.where(count > 0, wsum / np.maximum(count, 1), 0.0)
    return Grid(domain.grid.resolution * factor, shape), kind, wind


ADVECTION = ("upwind", "linear_upwind")


class SingularFieldError(ValueError):
    """The steady operator cannot be factorised: some free pocket receives more advective inflow
    than it can lose (a wind field that is not divergence-free blowing into a dead end faster than
    diffusion leaves it), so no finite steady concentration exists in floating point."""


class MeanFieldSolver:
    """Factorised steady advection-diffusion operator on a 2-D or 3-D grid of cell kinds.

    Parameters
    ----------
    grid
        The solver grid (2-D or 3-D).
    kind
        ``grid.shape`` FREE / obstacle / OUTLET cells.
    wind
        ``grid.shape + (ndim,)`` velocity at cell centres (m/s), drift included.
    diffusivity
        K in m^2/s (see :func:`matched_diffusivity`).
    advection
        ``"upwind"`` (first order) or ``"linear_upwind"`` (second order; the module docstring).
    """

    @classmethod
    def for_domain(cls, domain: DispersionDomain, diffusivity: float, drift: float = 0.0,
                   coarsen: int = 2, advection: str = "upwind") -> MeanFieldSolver:
        """The operator of one (room, flow, gas) on the room's 3-D grid coarsened by ``coarsen``;
        ``drift`` (m/s, > 0 rises) is the gas's buoyant vertical speed."""
        grid, kind, wind = _coarsen(domain, coarsen)
        wind = wind.copy()
        wind[..., 2] += drift * (kind == FREE)
        solver = cls(grid, kind, wind, diffusivity, advection)
        solver.domain = domain
        return solver

    def __init__(self, grid: Grid, kind: np.ndarray, wind: np.ndarray, diffusivity: float,
                 advection: str = "upwind"):
        if diffusivity <= 0:
            raise ValueError(f"diffusivity must be > 0 m^2/s, got {diffusivity}")
        if advection not in ADVECTION:
            raise ValueError(f"mean-field advection must be one of {ADVECTION}, got {advection!r}")
        self.domain = None
        self._planes: dict = {}
        ndim = grid.ndim
        # free cells sealed off from every outlet have no steady state (and receive no gas from
        # outside): they are excluded and read 0
        labels, _ = ndimage.label(kind == FREE, structure=ndimage.generate_binary_structure(ndim, 1))
        touching = np.unique(labels[ndimage.binary_dilation(kind == OUTLET) & (labels > 0)])
        if len(touching) == 0:
            raise ValueError("no free cell connects to an outlet: the mean field has no steady state")
        kind = np.where((kind == FREE) & ~np.isin(labels, touching), 1, kind).astype(np.int8)
        self.grid, self.kind = grid, kind
        self.bounded = advection == "upwind"  # first order never undershoots; second order can, a little
        h = self.grid.resolution
        area = h ** (ndim - 1)  # face area (per m of depth in 2-D)
        free = self.kind == FREE
        index = -np.ones(self.kind.shape, dtype=np.int64)
        index[free] = np.arange(int(free.sum()))
        self.index = index
        n = int(free.sum())
        rows, cols, vals = [], [], []
        diag = np.zeros(n)
        for axis in range(ndim):  # array axes [z,] y, x -> wind components [2,] 1, 0
            comp = ndim - 1 - axis
            lo = [slice(None)] * ndim
            hi = [slice(None)] * ndim
            lo[axis] = slice(0, -1)
            hi[axis] = slice(1, None)
            a_kind, b_kind = self.kind[tuple(lo)], self.kind[tuple(hi)]
            a_idx, b_idx = index[tuple(lo)], index[tuple(hi)]
            f = 0.5 * (wind[tuple(lo)][..., comp] + wind[tuple(hi)][..., comp]) * area  # flux a -> b, m^3/s
            d = diffusivity * area / h
            both = (a_kind == FREE) & (b_kind == FREE)
            ia, ib, fab = a_idx[both], b_idx[both], f[both]
            out_a = np.maximum(fab, 0.0)  # leaves a, enters b with the face value
            out_b = np.maximum(-fab, 0.0)  # leaves b, enters a with the face value
            if advection == "upwind":
                np.add.at(diag, ia, out_a + d)
                np.add.at(diag, ib, out_b + d)
                rows += [ia, ib, ia, ib]
                cols += [ib, ia, ib, ia]
                vals += [-out_b, -out_a, np.full(len(ia), -d), np.full(len(ib), -d)]
            else:  # second order: the face value from the upwind cell and the one before it
                pad = [(0, 0)] * ndim
                pad[axis] = (1, 1)
                padded = np.pad(index, pad, constant_values=-1)  # -1: not a free cell
                n_axis = self.kind.shape[axis]
                before, after = [slice(None)] * ndim, [slice(None)] * ndim
                before[axis] = slice(0, n_axis - 1)  # the cell upstream of a (flow a -> b)
                after[axis] = slice(3, n_axis + 2)  # the cell upstream of b (flow b -> a)
                np.add.at(diag, ia, d)
                np.add.at(diag, ib, d)
                rows += [ia, ib]
                cols += [ib, ia]
                vals += [np.full(len(ia), -d), np.full(len(ib), -d)]
                horizontal = axis >= ndim - 2  # vertical faces stay first order (the docstring says why)
                for up, down, flux, far in ((ia, ib, out_a, padded[tuple(before)][both]),
                                            (ib, ia, out_b, padded[tuple(after)][both])):
                    second = (far >= 0) & horizontal  # else first order
                    w_up = np.where(second, 1.5, 1.0) * flux
                    w_far = np.where(second, -0.5, 0.0) * flux
                    np.add.at(diag, up, w_up)  # what leaves the upwind cell ...
                    rows += [down, up[second], down[second]]
                    cols += [up, far[second], far[second]]
                    vals += [-w_up, w_far[second], -w_far[second]]  # ... enters the downwind one
            # outlets are open boundaries at c = 0: advective outflow plus diffusion into them
            to_outlet = (a_kind == FREE) & (b_kind == OUTLET)
            np.add.at(diag, a_idx[to_outlet], np.maximum(f[to_outlet], 0.0) + d)
            from_outlet = (a_kind == OUTLET) & (b_kind == FREE)
            np.add.at(diag, b_idx[from_outlet], np.maximum(-f[from_outlet], 0.0) + d)
        if n == 0:
            raise ValueError("the room has no free cell for the mean-field solve")
        if not np.any(diag > 0):
            raise ValueError("degenerate mean-field operator")
        entries = (np.concatenate([np.arange(n), *rows]), np.concatenate([np.arange(n), *cols]))
        self.matrix = sparse.csc_matrix((np.concatenate([diag, *vals]), entries), shape=(n, n))
        try:
            self._lu = splinalg.splu(self.matrix)
        except RuntimeError as err:  # SuperLU: "Factor is exactly singular"
            peclet = float(np.abs(wind).max()) * h / diffusivity
            raise SingularFieldError(
                f"mean-field operator is singular ({err}): the wind (max {np.abs(wind).max():.3g} m/s, cell Peclet "
                f"number {peclet:.3g}) blows into a closed pocket faster than diffusion "
                f"({diffusivity:.3g} m^2/s) leaves it") from None

    def solve(self, sources, strength: float) -> np.ndarray:
        """Steady concentration (ppm) on the solver grid (nz', ny', nx') for point sources (S, 3) m,
        each releasing ``strength`` ppm m^3/s."""
        rhs = np.zeros(self.matrix.shape[0])
        for s in np.atleast_2d(np.asarray(sources, dtype=float)):
            cell = tuple(self.grid.cell_of(s))
            k = self.index[cell]
            if k < 0:
                raise ValueError(f"source {s.tolist()} lies in a blocked or outlet-sealed mean-field cell")
            rhs[k] += strength
        c = np.zeros(self.kind.shape)
        c[self.kind == FREE] = self._lu.solve(rhs)
        return c

    def unit_solutions(self, cells: np.ndarray) -> np.ndarray:
        """(F, K) the steady concentrations in the F free solver cells (C order) of a unit release
        (1 ppm m^3/s) in each of the free solver cells ``cells`` (K, ndim) index: the columns of the
        operator's inverse, one back-substitution each (thread-safe; SuperLU releases the GIL)."""
        k = self.index[tuple(np.asarray(cells).T)]
        if np.any(k < 0):
            raise ValueError(f"unit responses need free solver cells; {int((k < 0).sum())} of {len(k)} are not")
        rhs = np.zeros((self.matrix.shape[0], len(k)))
        rhs[k, np.arange(len(k))] = 1.0
        return self._lu.solve(rhs)

    def unit_responses(self, cells: np.ndarray) -> np.ndarray:
        """Steady fields (K, nz', ny', nx') of :meth:`unit_solutions` on the solver grid (0 outside
        the free cells): the source-receptor functions of :mod:`smelldiff.mapping.source_term`."""
        solved = self.unit_solutions(cells)
        out = np.zeros((solved.shape[1],) + self.kind.shape)
        out[:, self.kind == FREE] = solved.T
        return out

    def _plane_points(self, z: float) -> np.ndarray:
        """(ny, nx, 3) m: the room's 2-D cell centres at height z."""
        xy = self.domain.grid.planar().cell_centres()
        return np.concatenate([xy, np.full(xy.shape[:-1] + (1,), float(z))], axis=-1)

    def plane_operator(self, z: float) -> sparse.csr_matrix:
        """(ny * nx, F) sparse: the free solver cells' values (as :meth:`unit_solutions` rows) ->
        the room's 2-D cell centres at height z, the operator form of :meth:`plane` (made once per
        height; operators made by :meth:`for_domain`)."""
        if z not in self._planes:
            op = linear_operator(self.grid, self._plane_points(z))
            self._planes[z] = op[:, np.flatnonzero(self.kind == FREE)].tocsr()
        return self._planes[z]

    def plane(self, c: np.ndarray, z: float) -> np.ndarray:
        """Trilinear resample of a solver-grid field to the room's 2-D cell centres at height z, (ny, nx)
        (operators made by :meth:`for_domain`)."""
        return sample_linear(c, self.grid, self._plane_points(z))
