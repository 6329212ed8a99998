"""A second look: after the sweep the robot visits stations around the map's peak and dwells at each.

The sweep passes each cell once, for a fraction of a second, so its map carries the plume's
intermittency; a peak it puts 0.4 m or 0.6 m from the source is hard to tell apart. A dwell of a
few seconds at stations on a small lattice around the peak averages the plume in time where the
evidence is most needed. The stations are the lattice points within ``radius`` of the peak (or of
any of several points, e.g. a posterior's credible region, the lattice anchored at the first) that
are in the room and clear of the inflated obstacles, visited row by row in alternating direction.
Where more than ``max_stations`` would fit, the lattice widens until they fit, so a wide region
costs the same time as a narrow one.
The robot moves between them at the sweep's speed along straight lines (a lower bound on the
travel time); only the readings taken while dwelling are used.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from smelldiff.world.occupancy import PlanningMaps


@dataclass(frozen=True)
class LocalLookConfig:
    """Settings of a second look (the suite's are in conf/suite/source_correction.yaml)."""

    radius: float  # m, stations within this distance of the peak (or of any of several points)
    spacing: float  # m, the station lattice (anchored at the peak, or the first point)
    dwell: float  # s at each station
    max_stations: int | None = None  # the lattice widens until at most this many fit; None: no limit

    def __post_init__(self):
        if self.radius <= 0 or self.spacing <= 0 or self.dwell <= 0:
            raise ValueError(f"local look needs radius, spacing and dwell > 0, got {self.radius} m, "
                             f"{self.spacing} m and {self.dwell} s")
        if self.max_stations is not None and (int(self.max_stations) != self.max_stations or self.max_stations < 1):
            raise ValueError(f"local look max_stations must be a whole number >= 1 or None, got {self.max_stations!r}")


def _lattice(points: np.ndarray, radius: float, spacing: float, maps: PlanningMaps) -> np.ndarray:
    """The free lattice points ``spacing`` m apart, anchored at ``points[0]``, within ``radius`` of
    any of ``points`` (K, 2) m, row by row in alternating direction."""
    anchor = points[0]
    lo = np.floor((points.min(axis=0) - radius - anchor) / spacing + 1e-9).astype(int)
    hi = np.ceil((points.max(axis=0) + radius - anchor) / spacing - 1e-9).astype(int)
    xs = anchor[0] + np.arange(lo[0], hi[0] + 1) * spacing
    ys = anchor[1] + np.arange(lo[1], hi[1] + 1) * spacing
    lattice = np.concatenate([np.column_stack([xs if i % 2 == 0 else xs[::-1], np.full(len(xs), y)])
                              for i, y in enumerate(ys)])
    near = cKDTree(points).query(lattice, distance_upper_bound=radius + 1e-9)[0] <= radius + 1e-9
    stations = lattice[near]
    inside = maps.grid.inside(stations)
    free = inside.copy()
    cells = maps.grid.cell_of(stations[inside])
    free[inside] = ~maps.inflated[tuple(cells.T)]
    return stations[free]


def look_stations(centre, maps: PlanningMaps, config: LocalLookConfig) -> np.ndarray:
    """(S, 2) m stations around ``centre``, one point (2,) m or several (K, 2) m (the lattice anchored
    at the first), in visiting order; (0, 2) when none is free."""
    points = np.atleast_2d(np.asarray(centre, dtype=float))[:, :2]
    spacing = config.spacing
    stations = _lattice(points, config.radius, spacing, maps)
    while config.max_stations is not None and len(stations) > config.max_stations:
        spacing *= 1.25
        stations = _lattice(points, config.radius, spacing, maps)
    return stations


def look_trajectory(start: np.ndarray, stations: np.ndarray, speed: float, sample_rate: float,
                    dwell: float) -> tuple[np.ndarray, np.ndarray]:
    """Sample positions (T, 3) m, one sample interval apart, of the robot going from ``start`` (3,) m
    through ``stations`` (S, 2) m (at ``start``'s height) and dwelling ``dwell`` s at each; and (T,)
    bool, True for the dwelling samples. The first sample is one interval after ``start``."""
    if speed <= 0 or sample_rate <= 0:
        raise ValueError(f"speed and sample_rate must be > 0, got {speed} m/s and {sample_rate} Hz")
    start = np.asarray(start, dtype=float)
    points = np.column_stack([stations, np.full(len(stations), start[2])])
    hop = speed / sample_rate  # m per sample while moving
    stay = max(int(round(dwell * sample_rate)), 1)
    legs, used, here = [], [], start
    for p in points:
        moves = int(np.ceil(np.linalg.norm(p - here) / hop - 1e-9))
        frac = np.arange(1, moves + 1)[:, None] / max(moves, 1)
        legs += [here + frac * (p - here), np.repeat(p[None], stay, axis=0)]
        used += [np.zeros(moves, dtype=bool), np.ones(stay, dtype=bool)]
        here = p
    if not legs:
        return np.zeros((0, 3)), np.zeros(0, dtype=bool)
    return np.concatenate(legs), np.concatenate(used)
