"""Spatial relations of the scene graph: each zone's source against the room's named places and
against the other zones, and the "where" part of a request resolved over them.

A zone's position is its source estimate (m). Its relations: the distance to every named place of
the room (obstacles by footprint, inlets and outlets by their segment on the wall), the nearest
obstacle, the distance to each wall and the nearest one (``north`` is +y, ``east`` +x), the
distance from the robot's spawn, and, for every other zone, the compass direction to it and
whether this zone is the stronger of the two (higher smoothed peak) and the nearer to the spawn.

:func:`resolve_where` reads one place phrase from a request: a named place ("crate 2",
``east_outlet``), an opening by kind ("the outlet", "the east inlet"), a side of the room ("the
north side": the zones in that half of the room), strength ("the stronger one", "the weakest")
or distance from the robot ("the one closest to me", "the farthest"). It returns the zones that
satisfy it, best first, or none when no zone does (a zone is *near* a place within ``NEAR`` m).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from smelldiff.world.room import Place

NEAR = 1.5  # m: a zone whose source lies this close to a place is near it
OPPOSITE = {"north": "south", "south": "north", "east": "west", "west": "east"}


def box_distance(point: np.ndarray, footprint: np.ndarray) -> float:
    """Distance (m) from ``point`` (2,) to the rectangle or segment ``footprint`` [[x0, y0], [x1, y1]]."""
    lo, hi = np.minimum(footprint[0], footprint[1]), np.maximum(footprint[0], footprint[1])
    return float(np.linalg.norm(np.maximum(np.maximum(lo - point, point - hi), 0.0)))


def compass(vector: np.ndarray) -> str:
    """The side a displacement (2,) points to: east / west when |dx| >= |dy|, else north / south."""
    dx, dy = float(vector[0]), float(vector[1])
    if abs(dx) >= abs(dy):
        return "east" if dx >= 0 else "west"
    return "north" if dy >= 0 else "south"


def zone_relations(size: np.ndarray, places: dict[str, Place], spawn: np.ndarray,
                   zones: list[tuple[str, np.ndarray, float]]) -> dict[str, dict]:
    """{zone id: relations} for ``zones`` [(id, position (2,) m, peak ppm)] in a room of ``size``
    (m) with named ``places`` (:meth:`Room.places`) and the robot's ``spawn`` (2,) m."""
    by_kind: dict[str, list[str]] = {}
    for name, p in places.items():
        by_kind.setdefault(p.kind, []).append(name)
    out = {}
    for zid, pos, peak in zones:
        pos = np.asarray(pos, dtype=float)[:2]
        dist = {name: box_distance(pos, p.footprint) for name, p in places.items()}
        nearest_first = sorted(dist.items(), key=lambda kv: kv[1])
        walls = {"west": pos[0], "east": size[0] - pos[0], "south": pos[1], "north": size[1] - pos[1]}
        rel = {"places": {n: round(d, 3) for n, d in nearest_first},
               "near": [n for n, d in nearest_first if d <= NEAR],
               "wall": min(walls, key=walls.get), "walls": {w: round(float(d), 3) for w, d in walls.items()},
               "spawn_distance_m": round(float(np.linalg.norm(pos - spawn[:2])), 3), "zones": {}}
        for kind in ("obstacle", "inlet", "outlet"):
            if by_kind.get(kind):
                rel[f"nearest_{kind}"] = min(by_kind[kind], key=dist.get)
        for oid, other, other_peak in zones:
            if oid == zid:
                continue
            other = np.asarray(other, dtype=float)[:2]
            rel["zones"][oid] = {
                "direction": compass(other - pos), "distance_m": round(float(np.linalg.norm(other - pos)), 3),
                "stronger": bool(peak > other_peak),
                "nearer_to_spawn": bool(np.linalg.norm(pos - spawn[:2]) < np.linalg.norm(other - spawn[:2]))}
        out[zid] = rel
    return out


@dataclass
class Where:
    """What a request's place phrase asks for: ``kind`` (place | opening | side | strength |
    distance), its ``value`` and the ``phrase`` matched."""

    kind: str
    value: str
    phrase: str


_SUPERLATIVES = {
    "strength": {"max": r"strong(?:er|est)|more intense|most intense|biggest|largest",
                 "min": r"weak(?:er|est)|faint(?:er|est)|smaller|smallest"},
    "distance": {"min": r"clos(?:er|est)(?: to (?:me|you|the robot|here))?|near(?:er|est)(?: to (?:me|you|here))?",
                 "max": r"farthest|furthest|further|farther"}}


def parse_where(text: str, places: dict[str, Place]) -> Where | None:
    """The place phrase of ``text``, if any (see the module docstring)."""
    low = text.lower()
    for name in sorted(places, key=len, reverse=True):  # a named place: "crate_2", "crate 2", "crate-2"
        spoken = re.escape(name).replace("_", "[ _-]?")
        m = re.search(rf"(?<![a-z0-9]){spoken}(?![a-z0-9])", low)
        if m:
            return Where("place", name, m.group(0))
    # "vent" and "exhaust" are left out: they name leak sources ("the septic tank vent", "the van's
    # exhaust") far more often than the room's openings
    m = re.search(r"\b(?:(north|south|east|west)(?:ern)? )?(inlet|outlet|air supply)\b", low)
    if m:
        kind = "inlet" if m.group(2) == "air supply" else m.group(2)
        return Where("opening", f"{m.group(1) or ''}:{kind}", m.group(0))
    m = re.search(r"\b(north|south|east|west)(?:ern)? (?:side|wall|end|part|corner|half)\b", low)
    if m:
        return Where("side", m.group(1), m.group(0))
    for kind, forms in _SUPERLATIVES.items():
        for value, pattern in forms.items():
            m = re.search(rf"\b(?:{pattern})\b", low)
            if m:
                return Where(kind, value, m.group(0))
    return None


def resolve_where(where: Where, relations: dict[str, dict], places: dict[str, Place],
                  peaks: dict[str, float]) -> list[str]:
    """The candidate zones (ids of ``relations``) that satisfy ``where``, best first; [] when none does."""
    ids = list(relations)
    if where.kind == "place":
        near = [z for z in ids if relations[z]["places"][where.value] <= NEAR]
        return sorted(near, key=lambda z: relations[z]["places"][where.value])
    if where.kind == "opening":
        wall, kind = where.value.split(":")
        named = [n for n, p in places.items() if p.kind == kind and (not wall or p.wall == wall)]
        near = [z for z in ids if any(relations[z]["places"][n] <= NEAR for n in named)]
        return sorted(near, key=lambda z: min(relations[z]["places"][n] for n in named))
    if where.kind == "side":  # in that half of the room, nearest that wall first
        walls = {z: relations[z]["walls"] for z in ids}
        on = [z for z in ids if walls[z][where.value] < walls[z][OPPOSITE[where.value]]]
        return sorted(on, key=lambda z: walls[z][where.value])
    key = (lambda z: peaks[z]) if where.kind == "strength" else (lambda z: relations[z]["spawn_distance_m"])
    return sorted(ids, key=key, reverse=where.value == "max")[:1]

