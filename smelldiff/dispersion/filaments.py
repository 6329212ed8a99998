"""GADEN-style filament dispersion (after Farrell et al. 2002), vectorised and compiled.

Each filament is a Gaussian puff carrying ``ppm_centre`` at birth with std ``sigma0``; its
variance grows as sigma^2 = sigma0^2 + gamma (t - t_birth), so its centre concentration is
ppm_centre (sigma0 / sigma)^3 (mass is conserved). One step of length dt:

1. advection by the trilinearly interpolated wind plus the buoyant drift
   v_z = g (1 - SG) rho_air C(t) 1e-6 / (18 mu)   (gaden_core's formula; rho_air = 1.205 kg/m^3,
   mu = 19e-6 Pa s, C(t) the filament's current centre concentration in ppm, SG its gas's
   specific gravity). ``obstacle_mode = "gaden"`` skips a move that would enter an obstacle or
   leave the room (filaments pile up at obstacle faces, as in the paper's data); ``"slide"``
   removes the blocked axis components (gaden_core);
2. turbulent position noise N(0, noise_std) per axis, kept only if the result is free;
3. a move into an outlet cell removes the filament.

Release: ``release_rate`` filaments/s accumulate and floor(acc) are released per step, each
uniformly in a cube of +-one cell around the source, redrawn until it lies in a free cell.
All randomness comes from the seeded ``numpy.random.Generator``; the compiled step consumes
pre-drawn noise, so results are bit-identical for a given seed.

Time step rule (CFL-like, GADEN's advice): dt * max|wind| <= cell size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from smelldiff.dispersion.domain import FREE, OUTLET, DispersionDomain

G = 9.81  # m/s^2
RHO_AIR = 1.205  # kg/m^3
MU_AIR = 19e-6  # Pa s
MODES = {"gaden": 0, "slide": 1}


@dataclass(frozen=True)
class FilamentConfig:
    """Filament-model parameters (defaults: GADEN's shipped example scenarios)."""

    dt: float = 0.1  # s
    release_rate: float = 10.0  # filaments / s
    ppm_centre: float = 10.0  # ppm at a filament's centre at birth
    sigma0: float = 0.1  # m
    gamma: float = 1e-3  # m^2/s (GADEN's 10 cm^2/s)
    noise_std: float = 0.02  # m per step and axis
    buoyancy: bool = True
    obstacle_mode: str = "gaden"

    def drift_per_ppm(self, specific_gravity: float) -> float:
        """Buoyant vertical speed per ppm of centre concentration (m/s/ppm); > 0 rises."""
        if not self.buoyancy:
            return 0.0
        return G * (1.0 - specific_gravity) * RHO_AIR * 1e-6 / (18.0 * MU_AIR)


@numba.njit(cache=True)
def _cell_kind(kind, res, x, y, z):
    nz, ny, nx = kind.shape
    ix = int(math.floor(x / res))
    iy = int(math.floor(y / res))
    iz = int(math.floor(z / res))
    if ix < 0 or iy < 0 or iz < 0 or ix >= nx or iy >= ny or iz >= nz:
        return np.int8(1)  # outside the room counts as obstacle
    return kind[iz, iy, ix]


@numba.njit(cache=True)
def trilinear(field, res, x, y, z, comp):
    """Cell-centred ``field[iz, iy, ix, comp]`` at a world point, clamped at the outer centres."""
    nz, ny, nx = field.shape[0], field.shape[1], field.shape[2]
    fx = min(max(x / res - 0.5, 0.0), nx - 1.0)
    fy = min(max(y / res - 0.5, 0.0), ny - 1.0)
    fz = min(max(z / res - 0.5, 0.0), nz - 1.0)
    ix = min(int(fx), nx - 2) if nx > 1 else 0
    iy = min(int(fy), ny - 2) if ny > 1 else 0
    iz = min(int(fz), nz - 2) if nz > 1 else 0
    ax, ay, az = fx - ix, fy - iy, fz - iz
    jx, jy, jz = min(ix + 1, nx - 1), min(iy + 1, ny - 1), min(iz + 1, nz - 1)
    c00 = field[iz, iy, ix, comp] * (1 - ax) + field[iz, iy, jx, comp] * ax
    c01 = field[iz, jy, ix, comp] * (1 - ax) + field[iz, jy, jx, comp] * ax
    c10 = field[jz, iy, ix, comp] * (1 - ax) + field[jz, iy, jx, comp] * ax
    c11 = field[jz, jy, ix, comp] * (1 - ax) + field[jz, jy, jx, comp] * ax
    return (c00 * (1 - ay) + c01 * ay) * (1 - az) + (c10 * (1 - ay) + c11 * ay) * az


@numba.njit(cache=True)
def _step(pos, birth, alive, n, t, dt, wind, kind, res, noise, drift, ppm_c, sigma0, gamma, mode):
    for f in range(n):
        if not alive[f]:
            continue
        x, y, z = pos[f, 0], pos[f, 1], pos[f, 2]
        sigma2 = sigma0 * sigma0 + gamma * (t - birth[f])
        centre = ppm_c * (sigma0 * sigma0 / sigma2) ** 1.5
        dx = trilinear(wind, res, x, y, z, 0) * dt
        dy = trilinear(wind, res, x, y, z, 1) * dt
        dz = (trilinear(wind, res, x, y, z, 2) + drift * centre) * dt
        k = _cell_kind(kind, res, x + dx, y + dy, z + dz)
        if k == OUTLET:
            alive[f] = False
            continue
        if k == FREE:
            x, y, z = x + dx, y + dy, z + dz
        elif mode == 1:  # slide: drop each axis component that is blocked on its own
            if _cell_kind(kind, res, x + dx, y, z) != FREE:
                dx = 0.0
            if _cell_kind(kind, res, x, y + dy, z) != FREE:
                dy = 0.0
            if _cell_kind(kind, res, x, y, z + dz) != FREE:
                dz = 0.0
            if _cell_kind(kind, res, x + dx, y + dy, z + dz) == FREE:
                x, y, z = x + dx, y + dy, z + dz
        nxp = x + noise[f, 0]
        nyp = y + noise[f, 1]
        nzp = z + noise[f, 2]
        k = _cell_kind(kind, res, nxp, nyp, nzp)
        if k == OUTLET:
            alive[f] = False
            continue
        if k == FREE:
            x, y, z = nxp, nyp, nzp
        pos[f, 0], pos[f, 1], pos[f, 2] = x, y, z


@numba.njit(cache=True)
def _count_steps(alive, n):
    total = 0
    for f in range(n):
        if alive[f]:
            total += 1
    return total


@numba.njit(cache=True)
def _free_points(points, kind, res):
    """(P,) bool: whether each point (P, 3) m lies in a FREE cell (Grid.cell_of's cells: the far
    face of the grid maps into the last cell)."""
    shape = kind.shape
    ok = np.zeros(points.shape[0], np.bool_)
    for i in range(points.shape[0]):
        idx = np.empty(3, np.int64)
        inside = True
        for a in range(3):  # x, y, z against array axes 2, 1, 0
            n = shape[2 - a]
            v = points[i, a]
            idx[a] = n - 1 if abs(v - n * res) <= 1e-12 else int(math.floor(v / res))
            inside = inside and 0 <= idx[a] < n
        ok[i] = inside and kind[idx[2], idx[1], idx[0]] == FREE
    return ok


class FilamentSimulation:
    """A running filament simulation of one gas from one or more sources.

    Parameters
    ----------
    domain
        Cell kinds and wind.
    sources
        (S, 3) release points in m (each must be in a free cell).
    rates
        (S,) release of each source relative to ``config.release_rate`` (None: 1 each); a source
        at rate 2 releases twice the filaments, so its plume carries twice the mass.
    specific_gravity
        Of the released gas (1 = neutral).
    config
        :class:`FilamentConfig`.
    seed
        Integer seed or ``numpy.random.Generator``.
    duration
        Planned simulated time in s (sizes the filament arrays; the simulation may run longer
        at the cost of a reallocation).
    """

    def __init__(self, domain: DispersionDomain, sources, specific_gravity: float,
                 config: FilamentConfig = FilamentConfig(), seed: int | np.random.Generator = 0,
                 duration: float = 300.0, rates=None):
        if config.obstacle_mode not in MODES:
            raise ValueError(f"obstacle_mode must be one of {sorted(MODES)}, got {config.obstacle_mode!r}")
        if config.dt <= 0:
            raise ValueError(f"dt must be > 0 s, got {config.dt}")
        wind_max = domain.max_wind()
        if config.dt * wind_max > domain.grid.resolution * (1 + 1e-9):
            raise ValueError(
                f"dt = {config.dt} s is too large for the wind: dt x max|wind| = {config.dt * wind_max:.3f} m exceeds "
                f"the cell size {domain.grid.resolution} m (need dt <= {domain.grid.resolution / wind_max:.4f} s)")
        self.domain = domain
        self.config = config
        self.sources = np.stack([domain.check_point(s, f"sources[{i}]")
                                 for i, s in enumerate(np.atleast_2d(np.asarray(sources, dtype=float)))])
        self.rates = np.ones(len(self.sources)) if rates is None else np.asarray(rates, dtype=float).ravel()
        if self.rates.shape != (len(self.sources),) or not np.all(np.isfinite(self.rates) & (self.rates > 0)):
            raise ValueError(f"rates must be one finite number > 0 per source ({len(self.sources)}), got {rates!r}")
        self.drift = config.drift_per_ppm(specific_gravity)
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        capacity = int(math.ceil(config.release_rate * duration * float(self.rates.sum()))) + 16
        self.pos = np.zeros((capacity, 3))
        self.birth = np.zeros(capacity)
        self.alive = np.zeros(capacity, dtype=np.bool_)
        self.n = 0  # filaments released so far
        self.t = 0.0
        self.steps = 0
        self.filament_steps = 0
        self._acc = np.zeros(len(self.sources))  # filaments owed per source

    def _grow(self, need: int) -> None:
        cap = max(need, 2 * len(self.pos))
        for name in ("pos", "birth", "alive"):
            old = getattr(self, name)
            new = np.zeros((cap,) + old.shape[1:], dtype=old.dtype)
            new[: len(old)] = old
            setattr(self, name, new)

    def _release(self) -> None:
        cfg = self.config
        self._acc += self.rates * (cfg.release_rate * cfg.dt)
        count = np.floor(self._acc + 1e-12).astype(np.int64)
        if not count.any():
            return
        self._acc -= count
        new = np.repeat(self.sources, count, axis=0)
        r = self.domain.grid.resolution
        kind = self.domain.kind
        points = new + self.rng.uniform(-r, r, size=new.shape)
        for _ in range(100):
            ok = _free_points(points, kind, r)
            if ok.all():
                break
            bad = ~ok
            points[bad] = new[bad] + self.rng.uniform(-r, r, size=(int(bad.sum()), 3))
        else:
            points[~ok] = new[~ok]  # the source cell itself is free (checked at construction)
        m = len(points)
        if self.n + m > len(self.pos):
            self._grow(self.n + m)
        self.pos[self.n : self.n + m] = points
        self.birth[self.n : self.n + m] = self.t
        self.alive[self.n : self.n + m] = True
        self.n += m

    def step(self) -> None:
        """Release, then advance every live filament by dt."""
        cfg = self.config
        self._release()
        noise = self.rng.normal(0.0, cfg.noise_std, size=(self.n, 3))
        self.filament_steps += _count_steps(self.alive, self.n)
        _step(self.pos, self.birth, self.alive, self.n, self.t, cfg.dt, self.domain.wind, self.domain.kind,
              self.domain.grid.resolution, noise, self.drift, cfg.ppm_centre, cfg.sigma0, cfg.gamma,
              MODES[cfg.obstacle_mode])
        self.t += cfg.dt
        self.steps += 1

    def run(self, duration: float) -> None:
        for _ in range(int(round(duration / self.config.dt))):
            self.step()

    def live(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions (N, 3) m, std sigma (N,) m and centre concentration (N,) ppm of live filaments."""
        cfg = self.config
        mask = self.alive[: self.n]
        sigma2 = cfg.sigma0**2 + cfg.gamma * (self.t - self.birth[: self.n][mask])
        centre = cfg.ppm_centre * (cfg.sigma0**2 / sigma2) ** 1.5
        return self.pos[: self.n][mask].copy(), np.sqrt(sigma2), centre
