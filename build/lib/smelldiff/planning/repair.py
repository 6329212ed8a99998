"""Deployed post-processing of a diffusion route: project waypoints out of inflated obstacles, then
replace every invalid segment by an A* subpath (paper: "every intersecting segment is replaced by
an A* subpath")."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from smelldiff.planning.astar import astar_grid
from smelldiff.planning.shortcut import shortcut_path
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.segments import grid_line_of_sight, path_segment_validity


@dataclass
class RepairReport:
    projected: int  # waypoints moved out of inflated obstacles
    invalid_grid_los: int  # original segments failing the half-cell grid line-of-sight test (after projection)
    invalid_continuous: int  # original segments failing the continuous checker (after projection); repaired
    segments: int


class RouteRepairer:
    """Projection and A* repair on one room's maps (the nearest-free-cell table is built once)."""

    def __init__(self, maps: PlanningMaps, cost: np.ndarray):
        self.maps = maps
        self.cost = cost
        self.free = ~maps.inflated
        self.h_scale = float(cost[self.free].min())
        _, self.nearest = ndimage.distance_transform_edt(maps.inflated, return_indices=True)

    def project(self, path: np.ndarray) -> tuple[np.ndarray, int]:
        grid = self.maps.grid
        cells = np.clip(grid.cell_of(path), 0, np.array(grid.shape) - 1)
        blocked = self.maps.inflated[cells[:, 0], cells[:, 1]] | ~grid.inside(path)
        out = path.copy()
        if blocked.any():
            target = self.nearest[:, cells[blocked, 0], cells[blocked, 1]].T
            out[blocked] = grid.centre_of(target)
        return out, int(blocked.sum())

    def repair(self, path: np.ndarray) -> tuple[np.ndarray | None, RepairReport, str]:
        """(repaired route or None, report, reason)."""
        r = self.maps.grid.resolution
        projected, n_proj = self.project(np.asarray(path, dtype=float))
        valid = path_segment_validity(self.maps.inflated, r, projected)
        los = np.array([grid_line_of_sight(self.maps.inflated, r, a, b)
                        for a, b in zip(projected[:-1], projected[1:], strict=True)])
        report = RepairReport(n_proj, int((~los).sum()), int((~valid).sum()), len(projected) - 1)
        pieces = [projected[:1]]
        grid = self.maps.grid
        for k, ok in enumerate(valid):
            a, b = projected[k], projected[k + 1]
            if ok:
                pieces.append(b[None])
                continue
            cells, _, _ = astar_grid(self.free, self.cost, grid.cell_of(a), grid.cell_of(b), r, self.h_scale)
            if len(cells) == 0:
                return None, report, f"segment {k} cannot be repaired: waypoint {b.tolist()} is unreachable"
            sub = np.vstack([a[None], grid.centre_of(cells), b[None]])
            sub = shortcut_path(self.maps.inflated, r, sub)
            pieces.append(sub[1:])
        route = np.vstack(pieces)
        keep = np.r_[True, np.any(np.diff(route, axis=0) != 0, axis=1)]
        return route[keep], report, "ok"
