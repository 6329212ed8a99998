"""Deploying a raw route: the paper's projection and A* repair, and the keep-off margin beyond the
robot radius, on small rooms made here."""

import numpy as np
import pytest

from smelldiff.planning.astar import AStarPlanner, astar_grid
from smelldiff.planning.repair import RouteRepairer
from smelldiff.planning.shortcut import shortcut_keeping_clearance
from smelldiff.world import PlanningMaps, path_valid
from smelldiff.world.room import room_from_dict


def maps_of(*boxes) -> PlanningMaps:
    room = room_from_dict({"name": "repair", "size": [8.0, 4.0, 2.0], "resolution": 0.1,
                           "obstacles": [{"min": [*lo, 0.0], "max": [*hi, 1.0]} for lo, hi in boxes]})
    return PlanningMaps(room)


def along(path: np.ndarray) -> np.ndarray:
    """Points every 2.5 cm or less along a polyline (K, 2) m."""
    return np.concatenate([np.linspace(a, b, max(2, int(np.linalg.norm(b - a) / 0.025) + 2))
                           for a, b in zip(path[:-1], path[1:], strict=True)])


def clearance_along(maps: PlanningMaps, path: np.ndarray) -> np.ndarray:
    """Clearance (m, the maps' cell-centre distance) along a polyline."""
    return maps.clearance[tuple(maps.grid.cell_of(along(path)).T)]


def distance_to_box(points: np.ndarray, lo, hi) -> np.ndarray:
    """Euclidean distance (m) from points (n, 2) to the axis-aligned box [lo, hi]."""
    return np.linalg.norm(points - np.clip(points, lo, hi), axis=1)


def repairer(maps: PlanningMaps, margin: float) -> RouteRepairer:
    return RouteRepairer(maps, AStarPlanner().cost_map(maps, None), margin)


def test_margin_keeps_a_route_that_hugs_the_inflation_off_the_wall():
    maps = maps_of(((3.0, 1.6), (5.0, 2.4)))
    # a raw route along the crate's south face, 0.33 m from it: valid, but 0.08 m outside the base
    raw = np.column_stack([np.linspace(1.0, 7.0, 32), np.r_[np.linspace(1.0, 1.27, 8), np.full(16, 1.27),
                                                           np.linspace(1.27, 1.0, 8)]])
    assert path_valid(maps.inflated, 0.1, raw)
    paper, report0, _ = repairer(maps, 0.0).repair(raw)
    np.testing.assert_array_equal(paper, raw)  # nothing to repair
    assert report0.margin_repaired == 0
    kept, report, reason = repairer(maps, 0.1).repair(raw)
    assert reason == "ok" and path_valid(maps.inflated, 0.1, kept)
    crate = ((3.0, 1.6), (5.0, 2.4))
    raw_pts, kept_pts = along(raw), along(kept)
    beside = (raw_pts[:, 0] >= 3.0) & (raw_pts[:, 0] <= 5.0)
    assert distance_to_box(raw_pts[beside], *crate).max() < 0.34  # about 0.08 m between the base and the crate
    beside = (kept_pts[:, 0] >= 3.0) & (kept_pts[:, 0] <= 5.0)
    assert distance_to_box(kept_pts[beside], *crate).min() > 0.39  # at least the margin along the face
    # the margin is read on cells: at the crate's corners the route may keep the raw route's room only
    assert distance_to_box(kept_pts, *crate).min() >= distance_to_box(raw_pts, *crate).min() - 1e-9
    np.testing.assert_array_equal(kept[[0, -1]], raw[[0, -1]])
    # the paper's counts do not depend on the margin; the margin's own repairs are counted apart
    assert (report.projected, report.invalid_continuous, report.invalid_grid_los) == (0, 0, 0)
    assert report.margin_repaired > 0
    assert np.linalg.norm(np.diff(kept, axis=0), axis=1).sum() < 1.1 * np.linalg.norm(np.diff(raw, axis=0),
                                                                                     axis=1).sum()


def test_a_passage_narrower_than_the_margin_is_still_taken():
    # the only way through: a gap of 8 cells, two rows free of the inflation and none of the margin
    maps = maps_of(((3.8, 0.0), (4.2, 1.6)), ((3.8, 2.4), (4.2, 4.0)))
    assert (~maps.inflated[:, 40]).sum() == 2
    raw = np.column_stack([np.linspace(1.0, 7.0, 32), np.full(32, 2.0)])
    assert path_valid(maps.inflated, 0.1, raw)
    route, _, reason = repairer(maps, 0.1).repair(raw)
    assert reason == "ok" and path_valid(maps.inflated, 0.1, route)
    assert np.linalg.norm(np.diff(route, axis=0), axis=1).sum() < 6.5


def test_shortcut_never_lowers_the_clearance_it_replaces():
    maps = maps_of(((3.0, 1.6), (5.0, 2.4)))
    rng = np.random.default_rng(0)
    r = maps.grid.resolution
    cost = AStarPlanner().cost_map(maps, None)
    free = np.argwhere(~maps.inflated)
    for _ in range(20):
        # a dense wiggly free path of cell centres, found by A* between random free cells
        free = np.argwhere(~maps.inflated)
        a, b = free[rng.integers(len(free), size=2)]
        cost = AStarPlanner().cost_map(maps, None)
        cells, _, _ = astar_grid(~maps.inflated, cost, a, b, r, float(cost[~maps.inflated].min()))
        if len(cells) < 3:
            continue
        path = maps.grid.centre_of(cells)
        floor = 0.4 + 1e-6
        short = shortcut_keeping_clearance(maps.inflated, r, path, maps.clearance, floor)
        assert path_valid(maps.inflated, r, short)
        np.testing.assert_array_equal(short[[0, -1]], path[[0, -1]])
        assert clearance_along(maps, short).min() >= min(floor, clearance_along(maps, path).min()) - 1e-9


def test_margin_must_be_a_distance():
    maps = maps_of(((3.0, 1.6), (5.0, 2.4)))
    for bad in (-0.1, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="margin"):
            repairer(maps, bad)
