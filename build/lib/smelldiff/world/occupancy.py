"""Occupancy rasters, robot-radius inflation and clearance maps.

A cell is occupied when its square (cube) overlaps an obstacle box with positive area (volume),
so boxes that are not aligned to the grid are covered conservatively. With ``walls=True`` the
outermost ring (shell) of cells is the room's wall.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from smelldiff.world.grid import Grid
from smelldiff.world.room import Room

_EPS = 1e-9  # m; tolerance for box faces that lie on cell faces


def _box_slice(lo: float, hi: float, r: float, n: int) -> slice:
    """Cells along one axis whose open interval overlaps ``(lo, hi)``."""
    start = max(0, math.floor(lo / r + _EPS))
    stop = min(n, math.ceil(hi / r - _EPS))
    return slice(start, max(start, stop))


def rasterize_boxes(boxes: np.ndarray, grid: Grid) -> np.ndarray:
    """Boolean raster of boxes.

    Parameters
    ----------
    boxes
        (M, 2, d) min/max corners in m, with d >= grid.ndim (extra axes are ignored).
    grid
        2-D or 3-D grid.

    Returns
    -------
    np.ndarray
        bool, ``grid.shape``; True where a cell overlaps a box.
    """
    occ = np.zeros(grid.shape, dtype=bool)
    counts = grid.counts_xyz
    for box in np.asarray(boxes, dtype=float):
        xyz = [_box_slice(box[0, a], box[1, a], grid.resolution, counts[a]) for a in range(grid.ndim)]
        occ[tuple(reversed(xyz))] = True
    return occ


def add_walls(occ: np.ndarray) -> np.ndarray:
    """Copy of ``occ`` with the outermost ring (2-D) or shell (3-D) of cells occupied."""
    out = occ.copy()
    for axis in range(out.ndim):
        index = [slice(None)] * out.ndim
        for end in (0, -1):
            index[axis] = end
            out[tuple(index)] = True
    return out


def occupancy_2d(room: Room, walls: bool = True) -> np.ndarray:
    """Planning occupancy (ny, nx): box footprints (any height) plus the wall ring."""
    occ = rasterize_boxes(room.boxes(planar=True), room.grid2d)
    return add_walls(occ) if walls else occ


def occupancy_3d(room: Room, walls: bool = True) -> np.ndarray:
    """Dispersion occupancy (nz, ny, nx): boxes plus the wall, floor and ceiling shell."""
    occ = rasterize_boxes(room.boxes(), room.grid3d)
    return add_walls(occ) if walls else occ


def inflation_cells(robot_radius: float, resolution: float) -> int:
    """Robot radius rounded up to whole cells (0.25 m at 0.1 m -> 3)."""
    return int(math.ceil(robot_radius / resolution - 1e-9))


def distance_cells(occ: np.ndarray) -> np.ndarray:
    """Euclidean distance, in cells, from each cell centre to the nearest occupied cell centre.

    0 on occupied cells; ``inf`` everywhere when nothing is occupied.
    """
    occ = np.asarray(occ, dtype=bool)
    if not occ.any():
        return np.full(occ.shape, np.inf)
    return ndimage.distance_transform_edt(~occ)


def inflate(occ: np.ndarray, n_cells: int) -> np.ndarray:
    """Occupancy grown by a disc (ball) of radius ``n_cells``: cells within that many cell
    lengths (centre to centre) of an occupied cell become occupied."""
    if n_cells <= 0:
        return np.asarray(occ, dtype=bool).copy()
    return distance_cells(occ) <= n_cells + 1e-9


def clearance_map(occ: np.ndarray, resolution: float) -> np.ndarray:
    """Clearance D in m: distance from each cell centre to the nearest *original* occupied cell
    centre (0 on occupied cells). Same shape as ``occ``."""
    return distance_cells(occ) * resolution


def free_components(free: np.ndarray) -> tuple[np.ndarray, int]:
    """4-connected (6-connected in 3-D) components of free cells: (labels, count).

    4-connectivity is exactly the reachability of 8-connected motion without corner cutting.
    """
    structure = ndimage.generate_binary_structure(free.ndim, 1)
    return ndimage.label(free, structure=structure)


class PlanningMaps:
    """The 2-D rasters a planner needs for one room, computed once.

    Attributes
    ----------
    grid : Grid
    occupancy : (ny, nx) bool, original occupied cells (walls included)
    inflated : (ny, nx) bool, occupancy inflated by the robot radius
    clearance : (ny, nx) float, m to the nearest original occupied cell
    """

    def __init__(self, room: Room, walls: bool = True, occupancy: np.ndarray | None = None):
        self.room = room
        self.grid = room.grid2d
        self.occupancy = occupancy_2d(room, walls=walls) if occupancy is None else np.asarray(occupancy, dtype=bool)
        if self.occupancy.shape != self.grid.shape:
            raise ValueError(f"occupancy {self.occupancy.shape} does not match the room grid {self.grid.shape}")
        self.inflation = inflation_cells(room.robot_radius, room.resolution)
        self.inflated = inflate(self.occupancy, self.inflation)
        self.clearance = clearance_map(self.occupancy, room.resolution)

    @classmethod
    def from_occupancy(cls, room: Room, occupancy: np.ndarray) -> PlanningMaps:
        """Maps of a stored occupancy raster (walls included) on ``room``'s grid."""
        return cls(room, occupancy=occupancy)
