"""The MovingAI 2-D grid pathfinding benchmark's files (Sturtevant 2012, movingai.com/benchmarks).

A map file has the header ``type octile``, ``height H``, ``width W``, ``map``, then H rows of W
characters: ``.`` and ``G`` are passable, everything else is blocked. A scenario file starts with
``version 1``; each line holds bucket, map name, width, height, start x, start y, goal x, goal y
and the optimal length, octile (straight 1, diagonal sqrt 2) without corner cutting, which is our
A*'s rule, so the listed length is the ground truth of :func:`~smelldiff.planning.astar.astar_grid`
on the map at resolution 1 with unit costs.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

PASSABLE = frozenset(".G")


class MovingAIFileError(ValueError):
    """A map or scenario file that does not follow the benchmark's format; the message names it."""


@dataclass(frozen=True)
class Scenario:
    """One query: ``start`` and ``goal`` as (x, y) cells, its ``bucket`` and the ``optimal`` length (cells)."""

    bucket: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float


def read_map(path: str | Path) -> np.ndarray:
    """(H, W) bool passable cells, row y = line y of the map (index [y, x])."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise MovingAIFileError(f"{path}: cannot read the map ({err})") from None
    header = {}
    for i, line in enumerate(lines[:4]):
        key, _, value = line.partition(" ")
        header[key] = value.strip()
        if key == "map":
            rows = lines[i + 1:]
            break
    else:
        raise MovingAIFileError(f"{path}: no 'map' line in the header {lines[:4]}")
    try:
        h, w = int(header["height"]), int(header["width"])
    except (KeyError, ValueError):
        raise MovingAIFileError(f"{path}: the header needs integer height and width, got {header}") from None
    rows = rows[:h]
    if len(rows) != h or any(len(r) < w for r in rows):
        raise MovingAIFileError(f"{path}: expected {h} rows of {w} cells")
    return np.array([[c in PASSABLE for c in r[:w]] for r in rows], dtype=bool)


def read_scenarios(path: str | Path) -> list[Scenario]:
    """Every scenario of a ``.scen`` file, in file order."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise MovingAIFileError(f"{path}: cannot read the scenarios ({err})") from None
    out = []
    for n, line in enumerate(lines[1:], start=2):
        parts = line.split()
        if not parts:
            continue
        try:
            bucket, sx, sy, gx, gy = int(parts[0]), *(int(v) for v in parts[4:8])
            out.append(Scenario(bucket, (sx, sy), (gx, gy), float(parts[8])))
        except (IndexError, ValueError):
            raise MovingAIFileError(f"{path}:{n}: expected 'bucket map w h sx sy gx gy length', got {line!r}") from None
    return out


def spread(scenarios: list[Scenario], count: int) -> list[Scenario]:
    """``count`` scenarios spread evenly over the file (which runs from the shortest bucket up)."""
    if count >= len(scenarios):
        return list(scenarios)
    idx = np.linspace(0, len(scenarios) - 1, count).round().astype(int)
    return [scenarios[i] for i in idx]


def octile_length(cells: np.ndarray) -> float:
    """Length of a path of (K, 2) cells in cells: 1 per straight move, sqrt 2 per diagonal."""
    steps = np.abs(np.diff(np.asarray(cells, dtype=np.int64), axis=0))
    diagonal = (steps == 1).all(axis=1)
    return float(np.count_nonzero(diagonal) * np.sqrt(2.0) + np.count_nonzero(~diagonal))
