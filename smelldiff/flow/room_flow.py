"""Steady room airflow with the built-in solver: inlet jets, outlets, walls and box obstacles.

Turbulence closure: a constant eddy viscosity set from the inlet turbulence, as a k-epsilon
model would see it at the inlet (the same inlet values the OpenFOAM backend uses):

    k = 1.5 (I U)^2,   nu_t = C_mu^(1/4) sqrt(k) l_m,   nu_eff = nu_air + nu_t

with turbulence intensity I, mixing length l_m and C_mu = 0.09; ``nu_t`` in the config
overrides the formula. Obstacles are 2-D footprints: the flow is solved in the horizontal plane
(and extruded in z for 3-D use). The solver grid may be finer than the room grid (``refine``);
velocities are averaged back onto the room grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smelldiff.flow.navier_stokes import FLUID, OUTLET, WALL, FlowDomain, SteadyNavierStokes, SteadySolution
from smelldiff.world.grid import Grid
from smelldiff.world.occupancy import free_components, rasterize_boxes
from smelldiff.world.room import Room

NU_AIR = 1.5e-5  # m^2/s, air at 20 C
C_MU = 0.09


class FlowSetupError(ValueError):
    """A room / inlet combination that cannot be solved (found before any solve starts)."""


@dataclass(frozen=True)
class TurbulenceClosure:
    """Constant eddy viscosity from inlet turbulence (see the module docstring)."""

    intensity: float = 0.05
    mixing_length: float = 0.1  # m
    nu_t: float | None = None  # m^2/s; overrides the formula when given

    def effective_viscosity(self, speed: float) -> float:
        """nu_air + nu_t in m^2/s for inlet speed ``speed`` (m/s)."""
        if self.nu_t is not None:
            return NU_AIR + float(self.nu_t)
        k = 1.5 * (self.intensity * speed) ** 2
        return NU_AIR + C_MU**0.25 * math.sqrt(k) * self.mixing_length


def room_domain(room: Room, speed: float, refine: int = 1) -> FlowDomain:
    """Cell kinds of the room's horizontal plane on the padded solver grid.

    Raises
    ------
    FlowSetupError
        A speed <= 0, no inlet or no outlet, an opening that no free cell touches, or
        obstacles that seal an inlet from every outlet.
    """
    if not speed > 0:
        raise FlowSetupError(f"inlet speed must be > 0 m/s, got {speed}")
    if not room.inlets or not room.outlets:
        raise FlowSetupError(f"room {room.name!r} needs at least one inlet and one outlet for a through-flow")
    if refine < 1:
        raise FlowSetupError(f"refine must be >= 1, got {refine}")
    h = room.resolution / refine
    grid = Grid.for_extent(tuple(room.size[:2]), h)
    ny, nx = grid.shape
    kind = np.full((ny + 2, nx + 2), WALL, dtype=np.int8)
    kind[1:-1, 1:-1] = np.where(rasterize_boxes(room.boxes(planar=True), grid), WALL, FLUID)
    labels, _ = free_components(kind == FLUID)
    wall_u, wall_v = np.zeros(kind.shape), np.zeros(kind.shape)
    normal = np.zeros(kind.shape + (2,), dtype=np.int64)
    # wall: (padded (j, i) of ring cell k along the wall, cells along it, inward normal (di, dj))
    ring = {
        "west": (lambda k: (k, np.zeros_like(k)), ny, (1, 0)),
        "east": (lambda k: (k, np.full_like(k, nx + 1)), ny, (-1, 0)),
        "south": (lambda k: (np.zeros_like(k), k), nx, (0, 1)),
        "north": (lambda k: (np.full_like(k, ny + 1), k), nx, (0, -1)),
    }
    regions = {"inlet": [], "outlet": []}
    for role, openings in (("inlet", room.inlets), ("outlet", room.outlets)):
        for index, opening in enumerate(openings):
            where, n_along, (di, dj) = ring[opening.wall]
            centres = (np.arange(n_along) + 0.5) * h
            k = np.flatnonzero((centres >= opening.span[0] - 1e-9) & (centres <= opening.span[1] + 1e-9)) + 1
            j, i = where(k)
            touching = kind[j + dj, i + di] == FLUID
            if not touching.any():
                raise FlowSetupError(f"{role}s[{index}] on the {opening.wall} wall (span {list(opening.span)} m): "
                                     "no free cell touches it")
            regions[role].append(set(labels[j[touching] + dj, i[touching] + di].tolist()))
            if role == "inlet":
                wall_u[j, i], wall_v[j, i] = speed * di, speed * dj
            else:
                kind[j, i] = OUTLET
                normal[j, i] = (di, dj)
    reachable = set().union(*regions["outlet"])
    for index, inlet_regions in enumerate(regions["inlet"]):
        if not inlet_regions & reachable:
            raise FlowSetupError(f"inlets[{index}]: obstacles seal it from every outlet")
    return FlowDomain(kind, wall_u, wall_v, normal, h)


def average_to_room(solution: SteadySolution, domain: FlowDomain, refine: int) -> np.ndarray:
    """Cell-centre velocity of the solver grid averaged onto the room grid, (ny, nx, 2) m/s;
    solver cells inside obstacles count as 0."""
    cells = np.where((domain.kind[1:-1, 1:-1] == FLUID)[..., None], solution.cell_velocity(), 0.0)
    if refine == 1:
        return cells
    ny, nx = cells.shape[0] // refine, cells.shape[1] // refine
    return cells.reshape(ny, refine, nx, refine, 2).mean(axis=(1, 3))


def solve_room_flow(room: Room, speed: float, closure: TurbulenceClosure, refine: int, tol: float,
                    max_newton: int) -> tuple[np.ndarray, SteadySolution]:
    """Steady flow in ``room`` with every inlet blowing at ``speed`` m/s, on a solver grid ``refine``
    times finer than the room's, Newton to residual ``tol`` (at most ``max_newton`` steps a stage).
    :class:`smelldiff.flow.backends.BuiltinFlow` holds the defaults.

    Returns
    -------
    velocity : (ny, nx, 2) m/s at the room's 2-D cell centres (0 inside obstacles)
    solution : the solver's padded-grid solution with its Newton residual history
    """
    domain = room_domain(room, speed, refine)
    solution = SteadyNavierStokes(domain).solve(closure.effective_viscosity(speed), tol=tol, max_newton=max_newton)
    velocity = average_to_room(solution, domain, refine)
    velocity[rasterize_boxes(room.boxes(planar=True), room.grid2d)] = 0.0
    return velocity, solution
