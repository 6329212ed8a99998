"""The 3-D space gas moves in: cell kinds (free / obstacle / outlet) and the wind on the room's 3-D grid."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from smelldiff.flow.field import FlowField
from smelldiff.world.grid import Grid
from smelldiff.world.occupancy import occupancy_3d
from smelldiff.world.room import Room

FREE, OBSTACLE, OUTLET = 0, 1, 2


@dataclass
class DispersionDomain:
    """kind : (nz, ny, nx) int8 FREE / OBSTACLE / OUTLET (walls, floor and ceiling are the outer
    shell of OBSTACLE cells, with OUTLET cells where the room's outlets are);
    wind : (nz, ny, nx, 3) m/s at cell centres."""

    room: Room
    grid: Grid
    kind: np.ndarray
    wind: np.ndarray

    @classmethod
    def build(cls, room: Room, flow: FlowField) -> DispersionDomain:
        grid = room.grid3d
        occ = occupancy_3d(room, walls=True)
        kind = np.where(occ, OBSTACLE, FREE).astype(np.int8)
        centres = [grid.axis_centres(a) for a in "xyz"]
        for opening in room.outlets:
            along = 1 - opening.normal_axis
            in_span = (centres[along] >= opening.span[0]) & (centres[along] <= opening.span[1])
            in_z = (centres[2] >= opening.z[0]) & (centres[2] <= opening.z[1])
            iz, ia = np.flatnonzero(in_z), np.flatnonzero(in_span)
            nz, ny, nx = kind.shape
            cells = {"west": (iz, ia, [0]), "east": (iz, ia, [nx - 1]),
                     "south": (iz, [0], ia), "north": (iz, [ny - 1], ia)}[opening.wall]
            kind[np.ix_(*cells)] = OUTLET
        if flow.ndim == 2:
            flow = flow.extruded(grid, kind == FREE)
        if flow.grid.shape != grid.shape:
            raise ValueError(f"flow grid {flow.grid.shape} does not match the room's 3-D grid {grid.shape}")
        return cls(room, grid, kind, np.ascontiguousarray(flow.velocity))

    def check_point(self, point, name: str = "source") -> np.ndarray:
        """A point (3,) m that must lie in a free cell of the room; raises ValueError otherwise."""
        p = np.asarray(point, dtype=float)
        if p.shape != (3,) or not self.grid.inside(p):
            raise ValueError(f"{name} {np.asarray(point).tolist()} is outside the room {self.grid.extent.tolist()} m")
        if self.kind[tuple(self.grid.cell_of(p))] != FREE:
            raise ValueError(f"{name} {p.tolist()} lies inside an obstacle or wall")
        return p

    def content_hash(self) -> str:
        """SHA-256 of the room, the cell kinds and the wind (bit-exact), for cache keys."""
        h = hashlib.sha256(self.room.content_hash().encode())
        h.update(self.kind.tobytes())
        h.update(np.ascontiguousarray(self.wind).tobytes())
        return h.hexdigest()

    def max_wind(self) -> float:
        return float(np.linalg.norm(self.wind, axis=-1).max())
