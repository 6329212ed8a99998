"""One procedural layout's training material: maps and A* expert trajectories.

Per layout: occupancy (walls included), inflated occupancy, a concentration channel C and an
auxiliary channel A (2-D steady mean-field solves in uniform wind of random direction, each from
a random free source, walls acting as open boundaries), then start-goal pairs sampled in free
space at least ``min_distance`` apart and planned with plain or gas-guided A* (a configured mix).
Each route is resampled to ``waypoints`` points by arc length, keeping its corners
(:func:`resample_route`), so the resampled route lies on the planned one; a route with more
corners than waypoints is resampled uniformly, and one whose chords then cut an inflated obstacle
is tried from the unshortened grid path and dropped (and counted) if that is invalid too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smelldiff.dispersion.domain import FREE, OUTLET
from smelldiff.dispersion.mean_field import MeanFieldSolver, SingularFieldError
from smelldiff.planning.astar import AStarPlanner, astar_grid
from smelldiff.planning.shortcut import shortcut_path
from smelldiff.world.layouts import procedural_room
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.segments import path_valid


@dataclass(frozen=True)
class ExpertConfig:
    size: tuple[float, float, float] = (10.0, 6.0, 3.0)
    resolution: float = 0.1
    cluttered_fraction: float = 0.5  # share of cluttered layouts (the rest scattered)
    trajectories_per_layout: int = 300
    waypoints: int = 32
    min_distance: float = 3.0  # m between start and goal
    gas_guided_fraction: float = 0.5  # share of gas-guided A* experts
    gas_weight: float = 2.0
    wind_speed: tuple[float, float] = (0.2, 1.0)  # m/s range of the uniform wind
    diffusivity: float = 0.0025  # m^2/s, the filament-matched K
    max_attempts_factor: int = 4  # request attempts per wanted trajectory before giving up


@dataclass
class LayoutSample:
    """Everything stored for one layout (arrays in array order [iy, ix]; paths in m)."""

    kind: str
    occupancy: np.ndarray  # (ny, nx) bool
    inflated: np.ndarray  # (ny, nx) bool
    concentration: np.ndarray  # (ny, nx) float32, C >= 0 (arbitrary units)
    auxiliary: np.ndarray  # (ny, nx) float32, A >= 0
    paths: np.ndarray  # (T, waypoints, 2) float32 m
    planner: np.ndarray  # (T,) int8: 0 plain A*, 1 gas-guided A*
    dropped: int  # requests whose resampled routes were invalid
    skipped: bool  # no free pair min_distance apart


def resample_route(path: np.ndarray, n: int) -> np.ndarray:
    """``n`` waypoints along a polyline, spaced by arc length within each segment, keeping every
    vertex when the polyline has at most ``n`` of them (so each new segment lies on the old route and
    validity is preserved). Intervals are shared among segments in proportion to their length
    (largest remainder, at least one each). With more than ``n`` vertices: uniform arc length."""
    path = np.asarray(path, dtype=float)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    keep = np.r_[True, seg > 1e-12]
    path, seg = path[keep], seg[seg > 1e-12]
    if len(path) > n or len(path) < 2:
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s = np.linspace(0.0, cum[-1], n)
        return np.column_stack([np.interp(s, cum, path[:, 0]), np.interp(s, cum, path[:, 1])])
    intervals = n - 1
    share = seg / seg.sum() * intervals
    counts = np.maximum(np.floor(share).astype(int), 1)
    while counts.sum() > intervals:  # the minimum of one per segment overshot: take from the longest
        counts[np.argmax(counts - share)] -= 1
    remainder = share - counts
    for k in np.argsort(-remainder)[: intervals - counts.sum()]:
        counts[k] += 1
    points = [path[k] + (path[k + 1] - path[k]) * (np.arange(c) / c)[:, None] for k, c in enumerate(counts)]
    return np.vstack(points + [path[-1:]])


def gas_channel(maps: PlanningMaps, rng: np.random.Generator, cfg: ExpertConfig, attempts: int = 8) -> np.ndarray:
    """Steady 2-D mean-field concentration from one random free source in uniform wind. Uniform
    wind is not divergence-free next to obstacles; when it blows into a dead end so hard that the
    operator is singular, another wind is drawn (from the same generator, so deterministic)."""
    kind = np.where(maps.occupancy, 1, FREE).astype(np.int8)
    kind[0, :] = kind[-1, :] = kind[:, 0] = kind[:, -1] = OUTLET  # open boundaries
    for attempt in range(attempts):
        angle = rng.uniform(0, 2 * np.pi)
        speed = rng.uniform(*cfg.wind_speed)
        wind = np.zeros(maps.grid.shape + (2,))
        wind[kind == FREE] = speed * np.array([np.cos(angle), np.sin(angle)])
        try:
            solver = MeanFieldSolver(maps.grid, kind, wind, cfg.diffusivity)
            break
        except SingularFieldError:
            if attempt == attempts - 1:
                raise
    free = np.argwhere(~maps.inflated & (solver.kind == FREE))  # robot-reachable and open to the boundary
    if len(free) == 0:
        return np.zeros(maps.grid.shape, dtype=np.float32)
    source = maps.grid.centre_of(free[rng.integers(len(free))])
    return np.maximum(solver.solve(source, 1.0), 0.0).astype(np.float32)  # round-off can dip below 0


def make_layout(index: int, seed: int, cfg: ExpertConfig) -> LayoutSample:
    """Layout ``index`` of the data set made from ``seed`` (deterministic)."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, index]))
    kind = "cluttered" if rng.random() < cfg.cluttered_fraction else "scattered"
    room = procedural_room(kind, rng, size=cfg.size, resolution=cfg.resolution, name=f"layout_{index:05d}")
    maps = PlanningMaps(room)
    conc = gas_channel(maps, rng, cfg)
    aux = gas_channel(maps, rng, cfg)
    c_norm = conc / max(float(conc.max()), 1e-12)
    planners = {0: AStarPlanner(gas_weight=0.0), 1: AStarPlanner(gas_weight=cfg.gas_weight)}
    costs = {k: p.cost_map(maps, c_norm) for k, p in planners.items()}
    free_mask = ~maps.inflated
    h_scale = {k: float(c[free_mask].min()) for k, c in costs.items()}
    free = np.argwhere(free_mask)
    centres = maps.grid.centre_of(free)
    extent = maps.grid.extent
    far_enough = np.linalg.norm(extent) >= cfg.min_distance and (
        np.ptp(centres[:, 0]) ** 2 + np.ptp(centres[:, 1]) ** 2 >= cfg.min_distance**2)
    paths, kinds, dropped = [], [], 0
    r = maps.grid.resolution
    attempts = 0
    while far_enough and len(paths) < cfg.trajectories_per_layout:
        attempts += 1
        if attempts > cfg.max_attempts_factor * cfg.trajectories_per_layout:
            break
        i, j = rng.integers(len(free), size=2)
        if np.linalg.norm(centres[i] - centres[j]) < cfg.min_distance:
            continue
        which = int(rng.random() < cfg.gas_guided_fraction)
        cells, cost, _ = astar_grid(free_mask, costs[which], free[i], free[j], r, h_scale[which])
        if len(cells) == 0:
            continue  # not reachable (procedural free space is connected, so this is rare)
        grid_path = maps.grid.centre_of(cells)
        route = shortcut_path(maps.inflated, r, grid_path)
        sampled = resample_route(route, cfg.waypoints)
        if not path_valid(maps.inflated, r, sampled):
            sampled = resample_route(grid_path, cfg.waypoints)
            if not path_valid(maps.inflated, r, sampled):
                dropped += 1
                continue
        paths.append(sampled)
        kinds.append(which)
    skipped = not paths
    return LayoutSample(kind, maps.occupancy, maps.inflated, conc, aux,
                        np.asarray(paths, dtype=np.float32).reshape(-1, cfg.waypoints, 2),
                        np.asarray(kinds, dtype=np.int8), dropped, skipped)
