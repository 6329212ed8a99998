"""The room: size, box obstacles ("CAD"), inlets and outlets, loaded from a validated world YAML.

World files follow this schema::

    name: reference_room
    size: [10.0, 6.0, 3.0]            # x, y, z in m; closed by walls
    resolution: 0.1                   # m per cell; must divide every extent
    obstacles: [{min: [x, y, z], max: [x, y, z], name: crate_1}, ...]
    inlets:  [{wall: west, span: [a, b], z: [z0, z1], name: supply_vent}, ...]
    outlets: [...]
    robot_radius: 0.25                # m
    spawn: [x, y, yaw]                # m, m, rad

Names are optional and unique; an unnamed obstacle is ``box_<k>`` (1-based, in file order), an
unnamed opening ``<wall>_inlet`` / ``<wall>_outlet`` (``_<k>`` appended when a wall has several).
They are what requests and the scene graph call the places; they do not change the physics, so
they are not part of :meth:`Room.content_hash`.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from smelldiff.config_files import load_yaml
from smelldiff.versioned_files import checked_file, is_finite_number
from smelldiff.world.grid import Grid

WALLS = {"west": (0, 0.0), "east": (0, 1.0), "south": (1, 0.0), "north": (1, 1.0)}
"""Wall name -> (axis normal to the wall, 0 = x / 1 = y; position as a fraction of that extent)."""

MAX_WORLD_BYTES = 2**20  # a world file is a few hundred bytes; a larger one is refused before it is read
_ROOM_KEYS = {"name", "size", "resolution", "obstacles", "inlets", "outlets", "robot_radius", "spawn"}
_REQUIRED_KEYS = {"name", "size", "resolution"}
_BOX_KEYS = {"min", "max"}
_OPENING_KEYS = {"wall", "span", "z"}
_NAME_PATTERN = re.compile(r"^[a-z][a-z0-9_]{0,39}$")


MAX_CELLS = 5e7
"""Cells of a room's 3-D grid (about 0.2 GB per float32 field): a larger room is refused up front."""


class WorldFileError(ValueError):
    """A world file (or world dict) that does not follow the schema; the message names the key."""


@dataclass(frozen=True)
class Box:
    """Axis-aligned box obstacle, corners in m, shape (3,) each."""

    min: np.ndarray
    max: np.ndarray
    name: str = ""

    def footprint(self) -> np.ndarray:
        """2-D ``[[xmin, ymin], [xmax, ymax]]`` in m, shape (2, 2)."""
        return np.stack([self.min[:2], self.max[:2]])

    def as_array(self) -> np.ndarray:
        """``[[xmin, ymin, zmin], [xmax, ymax, zmax]]`` in m, shape (2, 3)."""
        return np.stack([self.min, self.max])


@dataclass(frozen=True)
class Opening:
    """An inlet or outlet: an interval ``span`` (m) along ``wall`` between heights ``z`` (m)."""

    wall: str
    span: tuple[float, float]
    z: tuple[float, float]
    name: str = ""

    def centre(self, size: np.ndarray) -> np.ndarray:
        """(2,) m: the middle of the opening on its wall, for a room of ``size``."""
        axis, frac = WALLS[self.wall]
        out = np.zeros(2)
        out[axis] = frac * size[axis]
        out[1 - axis] = 0.5 * (self.span[0] + self.span[1])
        return out

    @property
    def normal_axis(self) -> int:
        return WALLS[self.wall][0]

    def inward_normal(self) -> np.ndarray:
        """Unit vector (3,) pointing from the wall into the room."""
        axis, frac = WALLS[self.wall]
        n = np.zeros(3)
        n[axis] = 1.0 if frac == 0.0 else -1.0
        return n


@dataclass(frozen=True)
class Place:
    """A named place: ``kind`` obstacle | inlet | outlet, ``footprint`` (2, 2) m [[xmin, ymin],
    [xmax, ymax]] (an opening's is its segment on the wall) and an opening's ``wall``."""

    name: str
    kind: str
    footprint: np.ndarray
    wall: str | None = None


@dataclass(frozen=True)
class Room:
    """A closed rectangular room with box obstacles and openings.

    The 2-D and 3-D grids share ``resolution``; every other room builds its rasters from here.
    """

    name: str
    size: np.ndarray  # (3,) m
    resolution: float
    obstacles: tuple[Box, ...] = ()
    inlets: tuple[Opening, ...] = ()
    outlets: tuple[Opening, ...] = ()
    robot_radius: float = 0.25
    spawn: np.ndarray = field(default_factory=lambda: np.array([1.0, 1.0, 0.0]))

    @property
    def grid2d(self) -> Grid:
        return Grid.for_extent(tuple(self.size[:2]), self.resolution)

    @property
    def grid3d(self) -> Grid:
        return Grid.for_extent(tuple(self.size), self.resolution)

    def boxes(self, planar: bool = False) -> np.ndarray:
        """All obstacles as an array (M, 2, 3) of min/max corners, or (M, 2, 2) footprints."""
        d = 2 if planar else 3
        if not self.obstacles:
            return np.zeros((0, 2, d))
        return np.stack([b.as_array()[:, :d] for b in self.obstacles])

    def to_dict(self, names: bool = True) -> dict[str, Any]:
        """Plain, YAML/JSON-serialisable form that :func:`room_from_dict` reads back (with the
        obstacles' and openings' ``names``, or without)."""

        def named(entry: dict[str, Any], name: str) -> dict[str, Any]:
            return entry | {"name": name} if names else entry

        def opening(o: Opening) -> dict[str, Any]:
            return named({"wall": o.wall, "span": list(o.span), "z": list(o.z)}, o.name)

        return {
            "name": self.name,
            "size": [float(v) for v in self.size],
            "resolution": float(self.resolution),
            "obstacles": [named({"min": b.min.tolist(), "max": b.max.tolist()}, b.name) for b in self.obstacles],
            "inlets": [opening(o) for o in self.inlets],
            "outlets": [opening(o) for o in self.outlets],
            "robot_radius": float(self.robot_radius),
            "spawn": [float(v) for v in self.spawn],
        }

    def places(self) -> dict[str, Place]:
        """Every named place of the room (obstacles, inlets, outlets) by name."""
        out = {b.name: Place(b.name, "obstacle", b.footprint()) for b in self.obstacles}
        for kind, openings in (("inlet", self.inlets), ("outlet", self.outlets)):
            for o in openings:
                a = o.centre(self.size)
                b = a.copy()
                along = 1 - o.normal_axis
                a[along], b[along] = o.span
                out[o.name] = Place(o.name, kind, np.stack([a, b]), o.wall)
        return out

    def content_hash(self) -> str:
        """SHA-256 of the canonical JSON of the room without names (used as a cache key by later rooms)."""
        blob = json.dumps(self.to_dict(names=False), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()


def _floats(value: Any, n: int, key: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise WorldFileError(f"{key}: expected {n} numbers, got {value!r}") from err
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise WorldFileError(f"{key}: expected {n} finite numbers, got {value!r}")
    return arr


def _number(value: Any, key: str) -> float:
    """One finite real number (not a bool, a string or a list)."""
    if not is_finite_number(value):
        raise WorldFileError(f"{key}: expected one finite number, got {value!r}")
    return float(value)


def _entries(value: Any, key: str) -> list:
    """A list of entries (None: none)."""
    if value is None:
        return []
    if not isinstance(value, list):
        raise WorldFileError(f"{key}: expected a list of entries, got {value!r}")
    return value


def _check_keys(entry: Any, allowed: set[str], required: set[str], key: str) -> None:
    if not isinstance(entry, dict):
        raise WorldFileError(f"{key}: expected a mapping, got {type(entry).__name__}")
    unknown = sorted(set(entry) - allowed)
    if unknown:
        raise WorldFileError(f"{key}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
    missing = sorted(required - set(entry))
    if missing:
        raise WorldFileError(f"{key}: missing key(s) {missing}")


def _name(entry: dict, key: str) -> str:
    name = entry.get("name", "")
    if name and not (isinstance(name, str) and _NAME_PATTERN.match(name)):
        raise WorldFileError(f"{key}.name: {name!r} must be lower-case letters, digits and '_', starting with a "
                             "letter (at most 40)")
    return name


def _box(entry: Any, size: np.ndarray, key: str) -> Box:
    _check_keys(entry, _BOX_KEYS | {"name"}, _BOX_KEYS, key)
    lo = _floats(entry["min"], 3, f"{key}.min")
    hi = _floats(entry["max"], 3, f"{key}.max")
    if np.any(hi <= lo):
        raise WorldFileError(f"{key}: max {hi.tolist()} must exceed min {lo.tolist()} on every axis")
    if np.any(lo < -1e-9) or np.any(hi > size + 1e-9):
        raise WorldFileError(
            f"{key}: box {lo.tolist()}..{hi.tolist()} lies outside the room of size {size.tolist()}"
        )
    return Box(lo, hi, _name(entry, key))


def _opening(entry: Any, size: np.ndarray, key: str) -> Opening:
    _check_keys(entry, _OPENING_KEYS | {"name"}, {"wall", "span"}, key)
    wall = entry["wall"]
    if not isinstance(wall, str) or wall not in WALLS:
        raise WorldFileError(f"{key}.wall: {wall!r} is not a wall; choose one of {sorted(WALLS)}")
    along = 1 - WALLS[wall][0]  # the axis running along the wall
    span = _floats(entry["span"], 2, f"{key}.span")
    z = _floats(entry.get("z", [0.0, size[2]]), 2, f"{key}.z")
    for name, (a, b), top in ((f"{key}.span", span, size[along]), (f"{key}.z", z, size[2])):
        if not (-1e-9 <= a < b <= top + 1e-9):
            raise WorldFileError(f"{name}: interval [{a}, {b}] must be increasing and within [0, {top}]")
    return Opening(wall, (float(span[0]), float(span[1])), (float(z[0]), float(z[1])), _name(entry, key))


def _named(obstacles: tuple[Box, ...], inlets: tuple[Opening, ...], outlets: tuple[Opening, ...]):
    """The same places with the default names filled in; a name used twice is an error."""
    from dataclasses import replace

    obstacles = tuple(b if b.name else replace(b, name=f"box_{k + 1}") for k, b in enumerate(obstacles))
    out = []
    for kind, openings in (("inlet", inlets), ("outlet", outlets)):
        walls = [o.wall for o in openings]
        named = []
        for k, o in enumerate(openings):
            suffix = f"_{walls[: k + 1].count(o.wall)}" if walls.count(o.wall) > 1 else ""
            named.append(o if o.name else replace(o, name=f"{o.wall}_{kind}{suffix}"))
        out.append(tuple(named))
    names = [b.name for b in obstacles] + [o.name for group in out for o in group]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise WorldFileError(f"obstacles / inlets / outlets: the name(s) {twice} are used more than once")
    return obstacles, out[0], out[1]


def room_from_dict(data: Any, source: str = "<dict>") -> Room:
    """Validate a world mapping and build the :class:`Room`.

    Raises
    ------
    WorldFileError
        Naming ``source`` and the offending key: unknown keys, boxes outside the room, a
        resolution that does not divide the size, openings on a wall that does not exist.
    """
    try:
        _check_keys(data, _ROOM_KEYS, _REQUIRED_KEYS, "world")
        size = _floats(data["size"], 3, "size")
        if np.any(size <= 0):
            raise WorldFileError(f"size: every extent must be > 0 m, got {size.tolist()}")
        resolution = _number(data["resolution"], "resolution")
        if resolution <= 0:
            raise WorldFileError(f"resolution: must be a finite number > 0 m, got {resolution}")
        cells = float(np.prod(np.round(size / resolution)))
        if cells > MAX_CELLS:
            raise WorldFileError(f"size: {size.tolist()} m at {resolution} m is {cells:.3g} cells of the 3-D grid, "
                                 f"more than the limit of {MAX_CELLS:.0e} (coarsen the resolution or split the room)")
        try:
            Grid.for_extent(tuple(size), resolution)
        except ValueError as err:
            raise WorldFileError(f"resolution: {err}") from err
        obstacles = tuple(_box(b, size, f"obstacles[{i}]") for i, b in enumerate(_entries(data.get("obstacles"),
                                                                                         "obstacles")))
        inlets = tuple(_opening(o, size, f"inlets[{i}]") for i, o in enumerate(_entries(data.get("inlets"), "inlets")))
        outlets = tuple(_opening(o, size, f"outlets[{i}]")
                        for i, o in enumerate(_entries(data.get("outlets"), "outlets")))
        obstacles, inlets, outlets = _named(obstacles, inlets, outlets)
        radius = _number(data.get("robot_radius", 0.25), "robot_radius")
        if radius < 0:
            raise WorldFileError(f"robot_radius: must be >= 0 m, got {radius}")
        spawn = _floats(data.get("spawn", [1.0, 1.0, 0.0]), 3, "spawn")
        if not (0 <= spawn[0] <= size[0] and 0 <= spawn[1] <= size[1]):
            raise WorldFileError(f"spawn: {spawn[:2].tolist()} lies outside the room")
    except WorldFileError as err:
        raise WorldFileError(f"{source}: {err}") from None
    return Room(str(data["name"]), size, resolution, obstacles, inlets, outlets, radius, spawn)


def world_dir() -> Path:
    """Folder of the committed world files (``conf/world``)."""
    return Path(str(resources.files("smelldiff") / "conf" / "world"))


def committed_worlds() -> list[str]:
    """Names of the committed worlds."""
    return sorted(p.stem for p in world_dir().glob("*.yaml"))


def load_room(world: str | Path) -> Room:
    """Load a world by committed name (``planning_map``) or by path to a world YAML file."""
    path = Path(world)
    if not path.suffix:
        path = world_dir() / f"{world}.yaml"
        if not path.exists():
            raise WorldFileError(f"world {world!r}: no such committed world; known: {committed_worlds()}")
    checked_file(path, WorldFileError, "world", MAX_WORLD_BYTES)
    try:
        data = load_yaml(path.read_text())
    except yaml.YAMLError as err:
        raise WorldFileError(f"{path}: not valid YAML ({err})") from None
    return room_from_dict(data, str(path))
