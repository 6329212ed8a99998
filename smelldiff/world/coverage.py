"""Serpentine (boustrophedon) sweep paths over a room's free space.

Lanes run along x at a fixed spacing in y. On each lane the free runs of the robot's inflated
free space (optionally shrunk by a margin) are visited in alternating direction; consecutive
runs are joined straight when that segment is valid, otherwise by the shortest grid path on the
motion graph. Runs in a free region other than the largest one cannot be reached and are left out.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csgraph

from smelldiff.world.motion_graph import motion_graph
from smelldiff.world.occupancy import PlanningMaps, free_components, inflate
from smelldiff.world.room import Room
from smelldiff.world.segments import segment_valid


def _free_runs(row: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) column of each run of True in a 1-D bool array."""
    padded = np.concatenate([[False], row, [False]]).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def serpentine_path(
    room: Room, lane_spacing: float = 0.5, margin: float = 0.0, height: float = 0.5
) -> np.ndarray:
    """Waypoints of a serpentine sweep.

    Parameters
    ----------
    room
        The room to sweep.
    lane_spacing
        Distance between lanes in m.
    margin
        Extra clearance in m kept beyond the robot-radius inflation.
    height
        Sensor height z in m (paper: 0.5 m).

    Returns
    -------
    np.ndarray
        (K, 3) waypoints [x, y, z] in m; every segment is valid on the swept free space.
    """
    if lane_spacing <= 0:
        raise ValueError(f"lane_spacing must be > 0 m, got {lane_spacing}")
    if not 0 <= height <= room.size[2]:
        raise ValueError(f"sweep height {height} m is outside the room's 0..{room.size[2]} m")
    maps = PlanningMaps(room)
    r = room.resolution
    blocked = inflate(maps.occupancy, maps.inflation + int(np.ceil(margin / r - 1e-9)))
    labels, count = free_components(~blocked)
    if count == 0:
        raise ValueError(f"room {room.name!r} has no free space to sweep (margin {margin} m)")
    largest = 1 + int(np.argmax(np.bincount(labels.ravel())[1:]))
    free = labels == largest
    grid = maps.grid
    lane_y = np.arange(lane_spacing / 2, grid.extent[1], lane_spacing)
    lane_rows = np.unique(grid.cell_of(np.column_stack([np.zeros_like(lane_y), lane_y]))[:, 0])
    runs: list[tuple[int, int, int]] = []  # (row, start column, end column) in travel order
    for lane, iy in enumerate(lane_rows):
        lane_runs = _free_runs(free[iy])
        if lane % 2:
            lane_runs = [(b, a) for a, b in reversed(lane_runs)]
        runs.extend((int(iy), a, b) for a, b in lane_runs)
    if not runs:
        raise ValueError(f"no sweep lane of room {room.name!r} crosses free space")
    graph = motion_graph(free, r)
    nx = grid.shape[1]
    points: list[np.ndarray] = []
    for k, (iy, a, b) in enumerate(runs):
        start = grid.centre_of(np.array([iy, a]))
        if k:
            prev = points[-1]
            if not segment_valid(blocked, r, prev, start):
                src = int(runs[k - 1][0] * nx + runs[k - 1][2])
                dst = iy * nx + a
                _, pred = csgraph.dijkstra(graph, indices=src, return_predecessors=True)
                chain = []
                node = pred[dst]
                while node != src and node >= 0:
                    chain.append(node)
                    node = pred[node]
                for node in reversed(chain):
                    points.append(grid.centre_of(np.array(divmod(int(node), nx))))
        points.append(start)
        if b != a:
            points.append(grid.centre_of(np.array([iy, b])))
    xy = np.asarray(points)
    return np.column_stack([xy, np.full(len(xy), height)])
