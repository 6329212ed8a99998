"""Deployed post-processing of a diffusion route: project waypoints out of inflated obstacles, then
replace every invalid segment by an A* subpath (paper: "every intersecting segment is replaced by
an A* subpath"). A run of consecutive replaced segments is shortened as one stretch, so a raw
waypoint between two of them does not leave a detour through its cell centre.

With a keep-off ``margin`` (ours), the deployed route also keeps that much room beyond the robot
radius where the map allows it: interior waypoints within the margin are nudged out of it when a
free cell lies within the margin plus one cell, and segments that pass within it are replaced by
A* subpaths (A*'s clearance cost keeps them off the obstacles; in a passage narrower than the
margin they pass as A* would, and their shortcuts never come closer to an obstacle than the
stretch they replace). A raw route hugging the inflation leaves a base that tracks with
a lag only the tracking error's width before contact. The report counts only the paper's
projection and repairs, so its numbers do not depend on the margin."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from smelldiff.planning.astar import astar_grid
from smelldiff.planning.shortcut import shortcut_keeping_clearance, shortcut_path
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.segments import grid_line_of_sight, path_segment_validity


@dataclass
class RepairReport:
    projected: int  # waypoints moved out of inflated obstacles
    invalid_grid_los: int  # original segments failing the half-cell grid line-of-sight test (after projection)
    invalid_continuous: int  # original segments failing the continuous checker (after projection); repaired
    segments: int
    margin_repaired: int = 0  # further segments replaced because they pass within the keep-off margin


class RouteRepairer:
    """Projection and A* repair on one room's maps (the nearest-free-cell tables are built once);
    ``margin`` m of keep-off room beyond the robot radius (0: the paper's repair only)."""

    def __init__(self, maps: PlanningMaps, cost: np.ndarray, margin: float = 0.0):
        if not (margin >= 0 and math.isfinite(margin)):
            raise ValueError(f"margin must be a finite distance >= 0 m, got {margin}")
        self.maps = maps
        self.cost = cost
        self.free = ~maps.inflated
        self.h_scale = float(cost[self.free].min())
        _, self.nearest = ndimage.distance_transform_edt(maps.inflated, return_indices=True)
        r = maps.grid.resolution
        self.margin_cells = int(math.ceil(margin / r - 1e-9))
        if self.margin_cells:
            reach = maps.inflation + self.margin_cells  # cells, as PlanningMaps inflates by the robot radius
            self.keep_off = maps.clearance <= (reach + 1e-9) * r  # the occupancy inflated by reach cells
            self.floor = reach * r + 1e-6  # m: the clearance of every cell outside keep_off
            self.nudge = margin + r
            self.off_distance, self.off_nearest = ndimage.distance_transform_edt(
                self.keep_off, sampling=r, return_indices=True)

    def project(self, path: np.ndarray) -> tuple[np.ndarray, int]:
        grid = self.maps.grid
        cells = np.clip(grid.cell_of(path), 0, np.array(grid.shape) - 1)
        blocked = self.maps.inflated[cells[:, 0], cells[:, 1]] | ~grid.inside(path)
        out = path.copy()
        if blocked.any():
            target = self.nearest[:, cells[blocked, 0], cells[blocked, 1]].T
            out[blocked] = grid.centre_of(target)
        return out, int(blocked.sum())

    def keep_off_margin(self, path: np.ndarray) -> np.ndarray:
        """Interior waypoints inside the margin moved to the nearest cell outside it, where that
        cell is within the margin plus one cell (the endpoints stay)."""
        out = path.copy()
        if not self.margin_cells or len(path) < 3:
            return out
        grid = self.maps.grid
        cells = grid.cell_of(path[1:-1])
        dist = self.off_distance[cells[:, 0], cells[:, 1]]
        move = (dist > 0) & (dist <= self.nudge + 1e-9)
        if move.any():
            target = self.off_nearest[:, cells[move, 0], cells[move, 1]].T
            out[1:-1][move] = grid.centre_of(target)
        return out

    def shortcut(self, path: np.ndarray) -> np.ndarray:
        """A repaired stretch (K, 2) m shortened: on the inflated map, keeping its clearance up to
        the margin when there is one."""
        r = self.maps.grid.resolution
        if self.margin_cells:
            return shortcut_keeping_clearance(self.maps.inflated, r, path, self.maps.clearance, self.floor)
        return shortcut_path(self.maps.inflated, r, path)

    def repair(self, path: np.ndarray) -> tuple[np.ndarray | None, RepairReport, str]:
        """(repaired route or None, report, reason)."""
        r = self.maps.grid.resolution
        projected, n_proj = self.project(np.asarray(path, dtype=float))
        valid = path_segment_validity(self.maps.inflated, r, projected)
        los = np.array([grid_line_of_sight(self.maps.inflated, r, a, b)
                        for a, b in zip(projected[:-1], projected[1:], strict=True)])
        report = RepairReport(n_proj, int((~los).sum()), int((~valid).sum()), len(projected) - 1)
        if self.margin_cells:
            projected = self.keep_off_margin(projected)
            roomy = path_segment_validity(self.keep_off, r, projected)
            report.margin_repaired = int((path_segment_validity(self.maps.inflated, r, projected) & ~roomy).sum())
            valid = roomy
        pieces = [projected[:1]]
        grid = self.maps.grid
        segments = np.arange(len(valid))
        for ok, run in itertools.groupby(segments, key=lambda k: bool(valid[k])):
            run = list(run)
            if ok:
                pieces.append(projected[run[0] + 1:run[-1] + 2])
                continue
            # a run of repaired segments: A* subpaths through its raw waypoints, shortened as one stretch
            stretch = [projected[run[0]][None]]
            for k in run:
                a, b = projected[k], projected[k + 1]
                cells, _, _ = astar_grid(self.free, self.cost, grid.cell_of(a), grid.cell_of(b), r, self.h_scale)
                if len(cells) == 0:
                    return None, report, f"segment {k} cannot be repaired: waypoint {b.tolist()} is unreachable"
                stretch += [grid.centre_of(cells), b[None]]
            pieces.append(self.shortcut(np.vstack(stretch))[1:])
        route = np.vstack(pieces)
        keep = np.r_[True, np.any(np.diff(route, axis=0) != 0, axis=1)]
        return route[keep], report, "ok"
