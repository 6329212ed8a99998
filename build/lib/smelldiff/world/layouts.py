"""Seeded procedural room layouts with ``scattered`` or ``cluttered`` box obstacles.

Boxes are snapped to the grid and added one at a time; a box is kept only if the inflated free
space stays one connected region, so every layout is fully traversable by the robot.
"""

from __future__ import annotations

import numpy as np

from smelldiff.world.occupancy import add_walls, free_components, inflate, inflation_cells, rasterize_boxes
from smelldiff.world.room import Room, room_from_dict

LAYOUT_KINDS = {
    # kind: (default density = box area / floor area, box side range in m)
    "scattered": (0.12, (0.4, 1.2)),
    "cluttered": (0.25, (0.2, 0.8)),
}


def procedural_room(
    kind: str,
    seed: int | np.random.Generator,
    size: tuple[float, float, float] = (10.0, 6.0, 3.0),
    resolution: float = 0.1,
    density: float | None = None,
    robot_radius: float = 0.25,
    max_attempts: int = 400,
    name: str | None = None,
) -> Room:
    """Generate a layout.

    Parameters
    ----------
    kind
        ``scattered`` (fewer, larger boxes) or ``cluttered`` (many small boxes).
    seed
        Integer seed or a ``numpy.random.Generator``.
    size
        Room extents (x, y, z) in m; the paper's frame is 10 m x 6 m.
    resolution
        Grid cell in m; box corners are snapped to it.
    density
        Target fraction of the floor covered by boxes (default per kind, see ``LAYOUT_KINDS``).
    robot_radius
        m; used for the connectivity check on the inflated free space.
    max_attempts
        Box proposals before giving up on reaching ``density``.

    Returns
    -------
    Room
        A valid room whose inflated free space is one 4-connected component.
    """
    if kind not in LAYOUT_KINDS:
        raise ValueError(f"layout kind {kind!r} is unknown; choose one of {sorted(LAYOUT_KINDS)}")
    default_density, (side_lo, side_hi) = LAYOUT_KINDS[kind]
    density = default_density if density is None else float(density)
    if not 0.0 <= density < 0.6:
        raise ValueError(f"density must be in [0, 0.6), got {density}")
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    base = room_from_dict(
        {"name": name or f"{kind}", "size": list(size), "resolution": resolution,
         "robot_radius": robot_radius}
    )
    grid = base.grid2d
    n_inflate = inflation_cells(robot_radius, resolution)
    extent = np.asarray(size[:2])
    walls = add_walls(np.zeros(grid.shape, dtype=bool))
    boxes: list[np.ndarray] = []
    footprint = np.zeros(grid.shape, dtype=bool)
    for _ in range(max_attempts):
        if footprint.mean() >= density:
            break
        side = rng.uniform(side_lo, side_hi, size=2)
        lo = rng.uniform(0.0, extent - side)
        lo = np.round(lo / resolution) * resolution
        hi = np.minimum(np.round((lo + side) / resolution) * resolution, extent)
        if np.any(hi - lo < resolution):
            continue
        box = np.stack([lo, hi])
        trial = footprint | rasterize_boxes(box[None], grid)
        _, n_regions = free_components(~inflate(walls | trial, n_inflate))
        if n_regions == 1:
            boxes.append(box)
            footprint = trial
    obstacles = [{"min": [*b[0].tolist(), 0.0], "max": [*b[1].tolist(), float(size[2])]} for b in boxes]
    data = base.to_dict() | {"obstacles": obstacles}
    return room_from_dict(data, f"procedural {kind} layout")
