"""Flow backends, each building a :class:`FlowField` on a room's 2-D grid.

``BuiltinFlow`` (the embedded default, steady Navier-Stokes with Newton's method),
``OpenFOAMFlow`` (simpleFoam k-epsilon reference), ``PotentialFlow`` (the inlet-to-outlet wind
of an open arena, turning around walls: zero normal velocity on every wall and obstacle face)
and ``UniformFlow`` (one wind vector over the free cells, for rooms without openings: it blows
through walls, so no gas simulation of a walled room should use it). Solved fields are cached on
disk by a hash of (room, inlet speed, backend config).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from smelldiff.cache import cached, config_key
from smelldiff.flow.field import FlowField, load_flow
from smelldiff.flow.openfoam import OpenFOAMSettings, solve_openfoam
from smelldiff.flow.potential import solve_potential_flow
from smelldiff.flow.room_flow import TurbulenceClosure, average_to_room, room_domain, solve_room_flow
from smelldiff.world.occupancy import occupancy_2d, rasterize_boxes
from smelldiff.world.room import Room

CACHE_VERSION = 2


def _fluid(room: Room) -> np.ndarray:
    return ~occupancy_2d(room, walls=False)


@dataclass
class BuiltinFlow:
    """Built-in steady solver (see ``smelldiff.flow.room_flow`` for the closure)."""

    speed: float = 1.0  # m/s at every inlet
    turbulence: dict = field(default_factory=dict)  # TurbulenceClosure fields (intensity, mixing_length, nu_t)
    refine: int = 1  # solver cells per room cell along each axis
    tol: float = 1e-8  # dimensionless Newton residual
    max_newton: int = 30  # Newton steps per continuation stage
    cache: bool = True  # reuse a cached solve of the same room and settings

    def solve(self, room: Room) -> FlowField:
        closure = TurbulenceClosure(**self.turbulence)
        settings = {"backend": "builtin", "speed": self.speed, "closure": asdict(closure), "refine": self.refine,
                    "tol": self.tol, "version": CACHE_VERSION}

        def compute() -> FlowField:
            velocity, solution = solve_room_flow(room, self.speed, closure, self.refine, self.tol, self.max_newton)
            meta = {**settings, "room": room.name, "room_hash": room.content_hash(),
                    "nu_eff": closure.effective_viscosity(self.speed), "residuals": solution.history}
            return FlowField(velocity, room.grid2d, _fluid(room), meta)

        return cached("flow", config_key(room.to_dict(), settings), compute, load_flow, self.cache)


@dataclass
class OpenFOAMFlow:
    """OpenFOAM simpleFoam (k-epsilon) reference backend."""

    speed: float = 1.0  # m/s at every inlet
    settings: dict = field(default_factory=dict)  # OpenFOAMSettings fields (turbulence, iterations, residual)
    cache: bool = True  # reuse a cached solve of the same room and settings

    def solve(self, room: Room) -> FlowField:
        s = OpenFOAMSettings(**self.settings)
        settings = {"backend": "openfoam", "speed": self.speed, **asdict(s), "version": CACHE_VERSION}

        def compute() -> FlowField:
            velocity, info = solve_openfoam(room, self.speed, s)
            meta = {**settings, "room": room.name, "room_hash": room.content_hash(), **info}
            return FlowField(velocity, room.grid2d, _fluid(room), meta)

        return cached("flow", config_key(room.to_dict(), settings), compute, load_flow, self.cache)


@dataclass
class PotentialFlow:
    """Potential flow from the room's inlets (``speed`` m/s) to its outlets (``smelldiff.flow.potential``),
    its cell-centre speeds capped at ``speed_cap`` x ``speed`` (the share of fluid cells capped is in
    the field's meta)."""

    speed: float = 0.5  # m/s at every inlet
    speed_cap: float = 2.0  # cell-centre speeds are capped at this multiple of the inlet speed
    cache: bool = True  # reuse a cached solve of the same room and settings

    def solve(self, room: Room) -> FlowField:
        settings = {"backend": "potential", "speed": self.speed, "speed_cap": self.speed_cap,
                    "version": CACHE_VERSION}

        def compute() -> FlowField:
            domain = room_domain(room, self.speed)
            velocity = average_to_room(solve_potential_flow(domain, self.speed), domain, 1)
            velocity[rasterize_boxes(room.boxes(planar=True), room.grid2d)] = 0.0
            # inviscid flow is singular at convex corners (a wall's end): a real flow separates there
            # at finite speed, so the cell-centre field is capped (the faces keep zero wall flux)
            speed = np.linalg.norm(velocity, axis=-1)
            cap = self.speed_cap * self.speed
            over = speed > cap
            velocity[over] *= (cap / speed[over])[:, None]
            meta = {**settings, "room": room.name, "room_hash": room.content_hash(),
                    "capped_share": float(over.sum() / max(int(_fluid(room).sum()), 1))}
            return FlowField(velocity, room.grid2d, _fluid(room), meta)

        return cached("flow", config_key(room.to_dict(), settings), compute, load_flow, self.cache)


@dataclass
class UniformFlow:
    """Uniform wind ``velocity`` [u, v] m/s over the free cells (no obstacle wakes)."""

    velocity: tuple[float, float] = (0.5, 0.0)

    def solve(self, room: Room) -> FlowField:
        fluid = _fluid(room)
        vel = np.zeros(room.grid2d.shape + (2,))
        vel[fluid] = np.asarray(self.velocity, dtype=float)
        meta = {"backend": "uniform", "velocity": list(self.velocity), "room": room.name,
                "speed": float(np.linalg.norm(self.velocity))}
        return FlowField(vel, room.grid2d, fluid, meta)
