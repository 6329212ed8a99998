"""One planning request from names and files (what ``smelldiff plan`` runs)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from smelldiff.config_files import build_entry, compose_entry, entry_path, override
from smelldiff.planning.result import PlanResult
from smelldiff.world.fields import load_field
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import load_room


def free_pairs(maps: PlanningMaps, n: int, min_distance: float = 3.0, seed: int = 0) -> list[tuple]:
    """``n`` start-goal pairs of free cell centres at least ``min_distance`` m apart, drawn with NumPy
    seed ``seed`` (the paper's protocol: 12 pairs, >= 3 m, seed 0)."""
    rng = np.random.default_rng(seed)
    free = maps.grid.centre_of(np.argwhere(~maps.inflated))
    if len(free) < 2:
        raise ValueError("fewer than two free cells: no start-goal pair can be drawn")
    pairs = []
    for _ in range(1000 * n):
        if len(pairs) == n:
            break
        a, b = free[rng.integers(len(free), size=2)]
        if np.linalg.norm(a - b) >= min_distance:
            pairs.append((a, b))
    if len(pairs) < n:
        raise ValueError(f"could not draw {n} free pairs at least {min_distance} m apart")
    return pairs


def _planner_overrides(overrides: dict | None, guidance: str | None) -> list[str]:
    if guidance is not None:
        entry_path("guidance", guidance)
    picks = [f"guidance={guidance}"] if guidance else []
    return picks + [override(k, v) for k, v in (overrides or {}).items()]


def planner_config(name: str, overrides: dict | None = None, guidance: str | None = None) -> dict:
    """The committed planner config ``conf/planner/<name>.yaml``, composed by Hydra (defaults lists
    included; ``guidance``: a conf/guidance/ option), with ``overrides`` (dotted keys, e.g.
    ``{"guidance.scale": 5}``) applied."""
    return compose_entry("planner", name, _planner_overrides(overrides, guidance))


def build_planner(name: str, overrides: dict | None = None, guidance: str | None = None):
    """The planner of :func:`planner_config`, built."""
    return build_entry("planner", name, _planner_overrides(overrides, guidance))


def plan_request(world: str, start, goal, planner: str = "astar", field: str | Path | None = None,
                 overrides: dict | None = None, guidance: str | None = None) -> PlanResult:
    """Load the world (and the concentration field, if given), build the planner and plan."""
    room = load_room(world)
    maps = PlanningMaps(room)
    concentration = None
    if field is not None:
        gf = load_field(field)
        if gf.grid.shape != maps.grid.shape or abs(gf.grid.resolution - maps.grid.resolution) > 1e-12:
            raise ValueError(
                f"field {field}: grid {gf.grid.shape} at {gf.grid.resolution} m does not match world "
                f"{room.name!r} ({maps.grid.shape} at {maps.grid.resolution} m)"
            )
        concentration = gf.normalised()
    model = build_planner(planner, overrides, guidance)
    model.warm_up()
    return model.plan(maps, start, goal, concentration)
