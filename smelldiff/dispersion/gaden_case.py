"""GADEN's own simulations (``../shared/external/gaden/*.npz``) as this project's types.

One archive holds 50 consecutive concentration snapshots of GADEN's z = 0 layer (ppm, (50, ny,
nx)), GADEN's wind per cell (m/s), the source, the 0.1 m cell size, the gas and the obstacle map
as a binary PGM. Read here:

- the room: the PGM's occupied cells as boxes from floor to ceiling (rows of cells merged into
  rectangles), the PGM's border ring as the room's wall shell, and each gap in that ring an
  opening: an outlet where GADEN's wind leaves the corridor through it, an inlet where it enters.
  The PGM's first row is the north edge (its rows run top down; the wind and snapshot arrays run
  south to north, and the PGM flipped matches their zero-wind cells);
- the flow: GADEN's wind as a 2-D :class:`~smelldiff.flow.field.FlowField` (extruded over the
  height by the dispersion domain);
- heights: our domain's floor is one cell of wall, so GADEN's z = 0 layer is our first free layer
  (z from 0.1 to 0.2 m): GADEN heights are raised by one cell (the source at z = 0.05 m is ours at
  0.15 m, and its snapshots are compared with our plane at 0.15 m).

The room's height is not in the archive; :data:`HEIGHT` is a choice (the fitted spread parameters
absorb what it changes).
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.flow.field import FlowField
from smelldiff.world.room import Box, Opening, Room

HEIGHT = 2.0  # m, the corridor's height (not in the archive)
KEYS = ("concentration_ppm", "iterations", "wind_u", "wind_v", "source_xyz", "cell_m", "gas", "obstacles_pgm")


class GadenCaseError(ValueError):
    """A GADEN case archive that is missing, unreadable or not of the documented layout."""


@dataclass
class GadenCase:
    """One GADEN simulation: ``snapshots`` (T, ny, nx) ppm of its z = 0 layer, our ``room`` and
    ``flow``, the ``source`` (3,) m in our heights, the ``plane_z`` (m) its layer is at in ours."""

    name: str
    room: Room
    flow: FlowField
    source: np.ndarray
    snapshots: np.ndarray
    iterations: np.ndarray
    gas: str
    plane_z: float

    @cached_property
    def mean(self) -> np.ndarray:
        """(ny, nx) the mean of the snapshots, ppm."""
        return self.snapshots.mean(axis=0)

    @cached_property
    def domain(self) -> DispersionDomain:
        """Our dispersion domain of the case: its room with GADEN's wind."""
        return DispersionDomain.build(self.room, self.flow)


def _runs(row: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) index runs of True in a 1-D bool array."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], row.astype(np.int8), [0]])))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist(), strict=True))


def occupied_boxes(occupied: np.ndarray, cell: float, height: float) -> list[Box]:
    """Boxes covering the True cells of ``occupied`` (ny, nx; row 0 south): runs along each row,
    merged with the identical runs of the rows above."""
    open_boxes: dict[tuple[int, int], int] = {}  # run -> first row
    boxes = []
    ny = occupied.shape[0]
    for iy in range(ny + 1):
        runs = set(_runs(occupied[iy])) if iy < ny else set()
        for run in [r for r in open_boxes if r not in runs]:
            y0 = open_boxes.pop(run)
            boxes.append(Box(np.array([run[0] * cell, y0 * cell, 0.0]), np.array([run[1] * cell, iy * cell, height])))
        for run in runs:
            open_boxes.setdefault(run, iy)
    return sorted(boxes, key=lambda b: (b.min[1], b.min[0]))


def _openings(occupied: np.ndarray, u: np.ndarray, v: np.ndarray, cell: float) -> tuple[list, list]:
    """(inlets, outlets): the gaps of the border ring, by the sign of the wind through them."""
    inlets, outlets = [], []
    ny, nx = occupied.shape
    sides = {"south": (~occupied[0, 1:-1], v[0, 1:-1], -1), "north": (~occupied[-1, 1:-1], v[-1, 1:-1], 1),
             "west": (~occupied[1:-1, 0], u[1:-1, 0], -1), "east": (~occupied[1:-1, -1], u[1:-1, -1], 1)}
    for wall, (gap, normal_speed, outward) in sides.items():
        for a, b in _runs(gap):
            span = (round((a + 1) * cell, 9), round((b + 1) * cell, 9))  # the ring's corners are never gaps
            leaving = outward * float(normal_speed[a:b].mean()) > 0
            (outlets if leaving else inlets).append(Opening(wall, span, (0.0, HEIGHT)))
    return inlets, outlets


def load_gaden_case(path: str | Path) -> GadenCase:
    """Read one case archive (module docstring); :class:`GadenCaseError` names the file and the problem."""
    from PIL import Image

    from smelldiff.versioned_files import MAX_NPZ_BYTES, checked_file

    path = checked_file(path, GadenCaseError, "GADEN case", MAX_NPZ_BYTES)
    try:
        with np.load(path, allow_pickle=False) as data:
            missing = [k for k in KEYS if k not in data.files]
            if missing:
                raise GadenCaseError(f"{path}: a GADEN case archive needs {missing} (README of ../shared/external)")
            arrays = {k: np.asarray(data[k]) for k in KEYS}
        pgm = np.array(Image.open(io.BytesIO(arrays["obstacles_pgm"].tobytes())))
    except (OSError, ValueError) as err:
        if isinstance(err, GadenCaseError):
            raise
        raise GadenCaseError(f"{path}: not a readable GADEN case archive ({type(err).__name__}: {err})") from None
    snapshots = arrays["concentration_ppm"].astype(np.float64)
    u, v = arrays["wind_u"].astype(np.float64), arrays["wind_v"].astype(np.float64)
    cell = float(arrays["cell_m"])
    if snapshots.ndim != 3 or u.shape != snapshots.shape[1:] or v.shape != u.shape or pgm.shape != u.shape:
        raise GadenCaseError(f"{path}: snapshots {snapshots.shape}, wind {u.shape} / {v.shape} and obstacle map "
                             f"{pgm.shape} must share one (ny, nx) grid")
    occupied = pgm[::-1] < 128  # the PGM's rows run north to south
    ny, nx = occupied.shape
    inlets, outlets = _openings(occupied, u, v, cell)
    interior = np.zeros_like(occupied)
    interior[1:-1, 1:-1] = occupied[1:-1, 1:-1]
    boxes = tuple(occupied_boxes(interior, cell, HEIGHT))
    room = Room(path.stem, np.array([nx * cell, ny * cell, HEIGHT]), cell, boxes, tuple(inlets), tuple(outlets))
    velocity = np.stack([u, v], axis=-1)
    velocity[occupied] = 0.0
    flow = FlowField(velocity, room.grid2d, ~occupied, {"backend": "gaden", "source": str(path)})
    source = np.asarray(arrays["source_xyz"], dtype=float) + np.array([0.0, 0.0, cell])
    return GadenCase(path.stem.removeprefix("gaden_"), room, flow, source, snapshots, arrays["iterations"],
                     str(arrays["gas"]), round(1.5 * cell, 9))
