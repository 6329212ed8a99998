"""Path metrics shared by every planner: length, exposure, minimum clearance and validity."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from smelldiff.planning.result import PathMetrics
from smelldiff.world.interpolation import sample_linear
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.paths import PAPER_SAMPLE_SPACING, path_length, sample_path
from smelldiff.world.segments import path_valid


class PathEvaluator:
    """Evaluates routes on one room's maps and one normalised concentration field.

    Parameters
    ----------
    maps
        The room's planning rasters.
    concentration
        (ny, nx) normalised C in [0, 1] (None = 0 everywhere).
    spacing
        Arc-length sample spacing in m (paper: 0.05).
    """

    def __init__(self, maps: PlanningMaps, concentration: np.ndarray | None = None,
                 spacing: float = PAPER_SAMPLE_SPACING):
        self.maps = maps
        self.concentration = np.zeros(maps.grid.shape) if concentration is None else np.asarray(concentration)
        self.spacing = spacing
        occupied = maps.grid.centre_of(np.argwhere(maps.occupancy))
        self._tree = cKDTree(occupied) if len(occupied) else None

    def clearance_at(self, points: np.ndarray) -> np.ndarray:
        """Exact distance (m) from points (N, 2) to the nearest original occupied cell centre."""
        if self._tree is None:
            return np.full(len(points), np.inf)
        return self._tree.query(points)[0]

    def __call__(self, path: np.ndarray) -> PathMetrics:
        samples = sample_path(path, self.spacing)
        return PathMetrics(
            length=path_length(path),
            exposure=float(sample_linear(self.concentration, self.maps.grid, samples).mean()),
            clearance=float(self.clearance_at(samples).min()),
            valid=path_valid(self.maps.inflated, self.maps.grid.resolution, path),
        )
