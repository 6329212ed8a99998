import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.sparse import csgraph

from smelldiff.cli import main
from smelldiff.planning import AStarPlanner, PlanningInputError, astar_grid, cell_cost, grid_search
from smelldiff.world import Grid, PlanningMaps, load_room, motion_graph, path_valid
from smelldiff.world.fields import GridField


@st.composite
def cost_maps(draw):
    ny, nx = draw(st.integers(2, 14)), draw(st.integers(2, 14))
    free = draw(arrays(np.bool_, (ny, nx), elements=st.booleans().map(lambda b: b or True) | st.booleans()))
    cost = draw(arrays(np.float64, (ny, nx), elements=st.floats(1.0, 4.0)))
    cells = np.argwhere(free)
    if len(cells) < 2:
        free[0, 0] = free[-1, -1] = True
        cells = np.argwhere(free)
    i, j = draw(st.integers(0, len(cells) - 1)), draw(st.integers(0, len(cells) - 1))
    return free, cost, cells[i], cells[j], draw(st.sampled_from([0.1, 1.0]))


@given(cost_maps())
@settings(max_examples=300, deadline=None)
def test_astar_cost_equals_dijkstra(case):
    free, cost, s, g, r = case
    cells, path_cost, _ = astar_grid(free, cost, s, g, r, float(cost[free].min()))
    checked = check_against_dijkstra(free, cost, s, g, r, cells, path_cost)
    if checked is None:
        return
    steps, dist = checked
    # the reported cost is the cost of the returned cell path
    recomputed = sum(r * np.hypot(*d) * cost[tuple(c)] for d, c in zip(steps, cells[1:], strict=True))
    assert abs(recomputed - path_cost) <= 1e-9 * max(1.0, dist)


def check_against_dijkstra(free, cost, s, g, r, cells, path_cost):
    """Dijkstra's cost from s to g on the motion graph equals ``path_cost``; the cell path runs from
    s to g in single moves, none into a blocked cell or cutting a corner. Returns (the moves,
    Dijkstra's cost), or None when g is unreachable (and the search said so)."""
    nx = free.shape[1]
    dist = csgraph.dijkstra(motion_graph(free, r, cost), indices=s[0] * nx + s[1])[g[0] * nx + g[1]]
    if np.isinf(dist):
        assert len(cells) == 0 and np.isinf(path_cost)
        return None
    assert abs(path_cost - dist) <= 1e-9 * max(1.0, dist)
    assert (cells[0] == s).all() and (cells[-1] == g).all()
    steps = np.diff(cells, axis=0)
    assert np.abs(steps).max(initial=0) <= 1
    for (dy, dx), c in zip(steps, cells[:-1], strict=True):
        assert free[tuple(c + [dy, dx])]
        if dy and dx:
            assert free[c[0] + dy, c[1]] and free[c[0], c[1] + dx]
    return steps, dist


@st.composite
def uniform_maps(draw):
    ny, nx = draw(st.integers(2, 24)), draw(st.integers(2, 24))
    density = draw(st.sampled_from([0.0, 0.1, 0.25, 0.4]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    free = rng.random((ny, nx)) >= density
    free[0, 0] = free[-1, -1] = True
    cells = np.argwhere(free)
    i, j = draw(st.integers(0, len(cells) - 1)), draw(st.integers(0, len(cells) - 1))
    return free, cells[i], cells[j], draw(st.sampled_from([0.1, 1.0])), draw(st.sampled_from([1.0, 1.3]))


@given(uniform_maps())
@settings(max_examples=400, deadline=None)
def test_jump_point_search_on_uniform_costs_equals_dijkstra(case):
    # grid_search runs jump point search when every free cell costs the same
    free, s, g, r, c = case
    cost = np.full(free.shape, c)
    cells, path_cost, _ = grid_search(free, cost, s, g, r, c)
    checked = check_against_dijkstra(free, cost, s, g, r, cells, path_cost)
    if checked is None:
        return
    steps, dist = checked
    assert (np.abs(steps).sum(axis=1) > 0).all()  # every cell once: no zero moves between jump points
    assert abs(r * c * np.hypot(steps[:, 0], steps[:, 1]).sum() - path_cost) <= 1e-9 * max(1.0, dist)


def test_stop_flags_mark_blocked_cells_and_forced_neighbours_per_direction():
    from smelldiff.planning.jump_point import BLOCKED, EAST, NORTH, SOUTH, WEST, stop_flags

    padded = np.zeros((14, 17), dtype=bool)
    padded[1:-1, 1:-1] = np.random.default_rng(3).random((12, 15)) > 0.3
    flags = stop_flags(padded)
    p = padded
    for y in range(1, 13):
        for x in range(1, 16):
            assert bool(flags[y, x] & BLOCKED) == (not p[y, x])
            for bit, (dy, dx) in ((EAST, (0, 1)), (WEST, (0, -1)), (SOUTH, (1, 0)), (NORTH, (-1, 0))):
                forced = any(p[y + sy, x + sx] and not p[y + sy - dy, x + sx - dx] for sy, sx in ((dx, dy), (-dx, -dy)))
                assert bool(flags[y, x] & bit) == forced, (y, x, bit)
    assert (flags[0] & BLOCKED).all() and (flags[:, -1] & BLOCKED).all()  # the border


def test_no_corner_cutting_through_a_diagonal_gap():
    free = np.array([[True, False], [False, True]])
    cells, cost, _ = astar_grid(free, np.ones((2, 2)), np.array([0, 0]), np.array([1, 1]), 1.0, 1.0)
    assert len(cells) == 0 and np.isinf(cost)


@st.composite
def rooms_and_requests(draw):
    from smelldiff.world import procedural_room

    room = procedural_room(draw(st.sampled_from(["scattered", "cluttered"])), draw(st.integers(0, 10_000)))
    maps = PlanningMaps(room)
    free = np.argwhere(~maps.inflated)
    i, j = draw(st.integers(0, len(free) - 1)), draw(st.integers(0, len(free) - 1))
    jitter = np.array([draw(st.floats(-0.049, 0.049)) for _ in range(4)])
    start = maps.grid.centre_of(free[i]) + jitter[:2]
    goal = maps.grid.centre_of(free[j]) + jitter[2:]
    return maps, start, goal


@given(rooms_and_requests(), st.sampled_from([0.0, 2.0]), st.sampled_from(["continuous", "grid"]))
@settings(max_examples=40, deadline=None)
def test_returned_paths_are_always_valid(case, gas_weight, los):
    maps, start, goal = case
    rng = np.random.default_rng(0)
    c = rng.uniform(0, 1, maps.grid.shape)
    result = AStarPlanner(gas_weight=gas_weight, line_of_sight=los).plan(maps, start, goal, c)
    assert result.success, result.reason  # procedural free space is connected
    assert path_valid(maps.inflated, maps.grid.resolution, result.path)
    assert result.metrics.valid
    np.testing.assert_allclose(result.path[0], start)
    np.testing.assert_allclose(result.path[-1], goal)
    # cost multipliers are >= 1, so the route is no longer than the grid path cost plus the
    # in-cell legs from the start and to the goal
    grid = maps.grid
    legs = sum(np.linalg.norm(p - grid.centre_of(grid.cell_of(p))) for p in (start, goal))
    assert result.metrics.length <= result.info["path_cost"] + legs + 1e-9


def test_unreachable_goal_and_blocked_endpoints():
    room = load_room("planning_map")
    maps = PlanningMaps(room)
    maps.inflated[:, 50:53] = True  # seal the map into two halves
    result = AStarPlanner().plan(maps, [1.0, 1.0], [9.0, 5.0])
    assert not result.success and "unreachable" in result.reason and len(result.path) == 0
    maps = PlanningMaps(room)
    with pytest.raises(PlanningInputError, match="start .* inside an inflated obstacle"):
        AStarPlanner().plan(maps, [2.3, 2.0], [9.0, 5.0])
    with pytest.raises(PlanningInputError, match="goal .* outside the room"):
        AStarPlanner().plan(maps, [1.0, 1.0], [19.0, 5.0])
    snapped = AStarPlanner(snap=True).plan(maps, [2.3, 2.0], [9.0, 5.0])
    assert snapped.success and snapped.info["start_snapped"] and not snapped.info["goal_snapped"]
    assert not maps.inflated[tuple(maps.grid.cell_of(snapped.path[0]))]


def test_gas_guidance_prefers_concentration():
    maps = PlanningMaps(load_room("reference_room"))
    grid = maps.grid
    c = np.zeros(grid.shape)
    c[grid.cell_of(np.array([0.0, 4.8]))[0]:, :] = 1.0  # a plume band along the north side
    plain = AStarPlanner().plan(maps, [1.0, 3.0], [9.0, 3.0], c)
    gas = AStarPlanner(gas_weight=2.0).plan(maps, [1.0, 3.0], [9.0, 3.0], c)
    assert gas.metrics.exposure > plain.metrics.exposure
    assert plain.metrics.length <= gas.metrics.length
    costs = cell_cost(maps.clearance, c, 2.0, 0.5, 0.6)
    assert costs.min() >= 1.0 and np.isclose(costs[maps.occupancy].max(), 1.5 + 2.0)


def test_plan_cli_json(tmp_path, capsys):
    room = load_room("planning_map")
    grid = room.grid2d
    field = GridField(np.linspace(0, 50, grid.shape[1])[None].repeat(grid.shape[0], 0), Grid(0.1, grid.shape),
                      "concentration", "ppm")
    path = field.save(tmp_path / "c.npz")
    rc = main(["plan", "--world", "planning_map", "--start", "1", "1", "--goal", "9", "5",
               "--planner", "gas_astar", "--field", str(path), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["success"] and out["path"][0] == [1.0, 1.0] and out["path"][-1] == [9.0, 5.0]
    assert set(out) >= {"success", "reason", "path", "length", "exposure", "clearance", "runtime_ms"}
    assert 0 < out["exposure"] <= 1
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    rc = main(["plan", "--world", "planning_map", "--start", "1", "1", "--goal", "9", "5",
               "--field", str(tmp_path / "bad.npz")])
    assert rc == 2 and "not a readable field file" in capsys.readouterr().err
    rc = main(["plan", "--world", "planning_map", "--start", "2.3", "2", "--goal", "9", "5", "--json"])
    assert rc == 2 and "inside an inflated obstacle" in capsys.readouterr().err
