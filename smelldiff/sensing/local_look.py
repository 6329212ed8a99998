"""A second look: after the sweep the robot visits stations around the map's peak and dwells at each.

The sweep passes each cell once, for a fraction of a second, so its map carries the plume's
intermittency; a peak it puts 0.4 m or 0.6 m from the source is hard to tell apart. A dwell of a
few seconds at stations on a small lattice around the peak averages the plume in time where the
evidence is most needed. The stations are the lattice points within ``radius`` of the peak that
are in the room and clear of the inflated obstacles, visited row by row in alternating direction.
The robot moves between them at the sweep's speed along straight lines (a lower bound on the
travel time); only the readings taken while dwelling are used.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smelldiff.world.occupancy import PlanningMaps


@dataclass(frozen=True)
class LocalLookConfig:
    """Settings of a second look (the suite's are in conf/suite/source_correction.yaml)."""

    radius: float  # m, stations within this distance of the peak
    spacing: float  # m, the station lattice (centred on the peak)
    dwell: float  # s at each station

    def __post_init__(self):
        if self.radius <= 0 or self.spacing <= 0 or self.dwell <= 0:
            raise ValueError(f"local look needs radius, spacing and dwell > 0, got {self.radius} m, "
                             f"{self.spacing} m and {self.dwell} s")


def look_stations(centre, maps: PlanningMaps, config: LocalLookConfig) -> np.ndarray:
    """(S, 2) m stations around ``centre`` (2,) m in visiting order; (0, 2) when none is free."""
    centre = np.asarray(centre, dtype=float)[:2]
    n = int(np.floor(config.radius / config.spacing + 1e-9))
    offsets = np.arange(-n, n + 1) * config.spacing
    rows = []
    for i, dy in enumerate(offsets):
        xs = offsets if i % 2 == 0 else offsets[::-1]
        row = np.column_stack([centre[0] + xs, np.full(len(xs), centre[1] + dy)])
        rows.append(row[np.hypot(xs, dy) <= config.radius + 1e-9])
    points = np.concatenate(rows)
    inside = maps.grid.inside(points)
    free = inside.copy()
    cells = maps.grid.cell_of(points[inside])
    free[inside] = ~maps.inflated[tuple(cells.T)]
    return points[free]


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
