import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smelldiff.dispersion.concentration import concentration_at, concentration_plane, obstacle_sums
from smelldiff.dispersion.domain import FREE, OBSTACLE, DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig, FilamentSimulation, _free_points
from smelldiff.dispersion.gases import UnknownGasError, gas_catalogue, get_gas
from smelldiff.dispersion.plume_validation import plume_widths
from smelldiff.flow.backends import UniformFlow
from smelldiff.flow.field import FlowField
from smelldiff.world import room_from_dict


def small_room(obstacles=(), size=(4.0, 3.0, 2.0)):
    return room_from_dict({"name": "small", "size": list(size), "resolution": 0.1,
                           "obstacles": [{"min": list(lo), "max": list(hi)} for lo, hi in obstacles],
                           "inlets": [{"wall": "west", "span": [0.0, size[1]]}],
                           "outlets": [{"wall": "east", "span": [0.0, size[1]]}]})


def test_catalogue():
    cat = gas_catalogue()
    assert set(cat) == {"methane", "chlorine", "carbon_monoxide", "ethanol", "helium", "gasoline_vapor",
                        "ammonia", "hydrogen_sulfide"}
    assert get_gas("chlorine").specific_gravity == 2.48 and "swimming" in get_gas("chlorine").description
    with pytest.raises(UnknownGasError, match="known gases: ammonia, carbon_monoxide"):
        get_gas("xenon")


def mean_height(sg, seconds=20.0):
    room = small_room()
    domain = DispersionDomain.build(room, UniformFlow((0.0, 0.0)).solve(room))
    sim = FilamentSimulation(domain, [[2.0, 1.5, 1.0]], sg, FilamentConfig(), seed=3, duration=seconds)
    sim.run(seconds)
    return sim.live()[0][:, 2].mean()


def test_chlorine_sinks_and_helium_rises():
    neutral = mean_height(1.0)
    assert mean_height(get_gas("chlorine").specific_gravity) < neutral - 0.2
    assert mean_height(get_gas("helium").specific_gravity) > neutral + 0.2
    assert abs(neutral - 1.0) < 0.1


@st.composite
def scenarios(draw):
    lo = [draw(st.floats(0.8, 2.4)), draw(st.floats(0.3, 1.8)), 0.0]
    hi = [lo[0] + draw(st.floats(0.2, 1.0)), lo[1] + draw(st.floats(0.2, 1.0)), draw(st.floats(0.5, 2.0))]
    room = small_room([(lo, hi)])
    wind = (draw(st.floats(-0.7, 0.7)), draw(st.floats(-0.7, 0.7)))  # |wind| < 1 m/s: dt 0.1 s is valid
    mode = draw(st.sampled_from(["gaden", "slide"]))
    sg = draw(st.sampled_from([0.14, 1.0, 2.48]))
    return room, wind, mode, sg, draw(st.integers(0, 1000))


@given(scenarios())
@settings(max_examples=25, deadline=None)
def test_no_filament_ever_ends_inside_an_obstacle(case):
    room, wind, mode, sg, seed = case
    flow = UniformFlow(wind).solve(room)
    domain = DispersionDomain.build(room, flow)
    free = np.argwhere(domain.kind == FREE)
    rng = np.random.default_rng(seed)
    source = domain.grid.centre_of(free[rng.integers(len(free))])
    sim = FilamentSimulation(domain, [source], sg, FilamentConfig(obstacle_mode=mode), seed=seed, duration=15)
    for _ in range(15):
        sim.run(1.0)
        pos = sim.live()[0]
        cells = domain.grid.cell_of(pos)
        assert domain.grid.index_in_range(cells).all()
        assert np.all(domain.kind[tuple(cells.T)] == FREE)


def test_determinism_and_outlets():
    room = small_room()
    domain = DispersionDomain.build(room, UniformFlow((0.8, 0.0)).solve(room))
    runs = []
    for _ in range(2):
        sim = FilamentSimulation(domain, [[0.5, 1.5, 1.0]], 1.0, FilamentConfig(), seed=11, duration=30)
        sim.run(30.0)
        runs.append(sim.live()[0])
    np.testing.assert_array_equal(runs[0], runs[1])
    # 0.8 m/s over 3.5 m: filaments older than ~5 s have left through the east outlet
    assert sim.n == 300 and len(runs[0]) < 80


def test_a_source_at_twice_the_rate_releases_twice_the_filaments():
    """Per-source release rates: ones give the default run draw for draw; a source at rate 2
    releases twice the filaments of one at rate 1 (each filament carries the same mass)."""
    room = small_room()
    domain = DispersionDomain.build(room, UniformFlow((0.8, 0.0)).solve(room))
    sources = [[0.5, 1.5, 1.0], [0.5, 0.5, 1.0]]
    plain = FilamentSimulation(domain, sources, 1.0, FilamentConfig(), seed=3, duration=10)
    ones = FilamentSimulation(domain, sources, 1.0, FilamentConfig(), seed=3, duration=10, rates=[1.0, 1.0])
    for sim in (plain, ones):
        sim.run(10.0)
    np.testing.assert_array_equal(plain.live()[0], ones.live()[0])
    mixed = FilamentSimulation(domain, sources, 1.0, FilamentConfig(), seed=3, duration=10, rates=[2.0, 1.0])
    mixed.run(10.0)
    assert plain.n == 200 and mixed.n == 300  # 10 filaments / s for 10 s from each, the first twice over
    for bad in ([1.0], [1.0, 0.0], [1.0, float("nan")]):
        with pytest.raises(ValueError, match="rates must be one finite number > 0 per source"):
            FilamentSimulation(domain, sources, 1.0, FilamentConfig(), seed=3, rates=bad)


def test_bad_inputs():
    room = small_room([((1.0, 1.0, 0.0), (2.0, 2.0, 1.0))])
    domain = DispersionDomain.build(room, UniformFlow((0.5, 0.0)).solve(room))
    with pytest.raises(ValueError, match="inside an obstacle"):
        FilamentSimulation(domain, [[1.5, 1.5, 0.5]], 1.0)
    with pytest.raises(ValueError, match="outside the room"):
        FilamentSimulation(domain, [[5.5, 1.5, 0.5]], 1.0)
    with pytest.raises(ValueError, match="too large for the wind"):
        FilamentSimulation(domain, [[0.5, 0.5, 0.5]], 1.0, FilamentConfig(dt=0.5))


def test_gas_never_leaks_through_a_wall():
    room = small_room([((1.9, 0.0, 0.0), (2.1, 3.0, 2.0))])  # a full-height wall across the room
    grid = room.grid3d
    still = FlowField(np.zeros(grid.shape + (3,)), grid, np.ones(grid.shape, dtype=bool))
    domain = DispersionDomain.build(room, still)
    filaments = (np.array([[1.7, 1.5, 1.0]]), np.array([0.3]), np.array([10.0]))
    left, right = concentration_at(np.array([[1.5, 1.5, 1.0], [2.3, 1.5, 1.0]]), filaments, domain.kind, 0.1)
    assert left > 1.0 and right == 0.0
    open_room = DispersionDomain.build(small_room(), still)
    assert concentration_at(np.array([[2.3, 1.5, 1.0]]), filaments, open_room.kind, 0.1)[0] > 0.1
    plane = concentration_plane(1.0, grid.planar().shape, filaments, domain.kind, 0.1)
    assert plane[:, 21:].max() == 0.0 and plane[:, :19].max() > 1.0


def test_the_plane_skips_the_line_of_sight_march_only_where_the_answer_is_the_same():
    room = small_room([((1.9, 0.0, 0.0), (2.1, 1.8, 2.0)), ((0.8, 2.2, 0.0), (1.2, 2.6, 1.2)),
                       ((2.8, 0.5, 0.0), (3.4, 1.0, 0.5))])  # a table top on the plane z = 0.5 m's face
    grid = room.grid3d
    still = FlowField(np.zeros(grid.shape + (3,)), grid, np.ones(grid.shape, dtype=bool))
    domain = DispersionDomain.build(room, still)
    rng = np.random.default_rng(3)
    pos = rng.uniform([0.1, 0.1, 0.1], [3.9, 2.9, 1.9], size=(400, 3))
    pos = pos[domain.kind[tuple(grid.cell_of(pos).T)] == FREE]  # beside walls, boxes and in the open
    filaments = (pos, rng.uniform(0.05, 0.5, len(pos)), rng.uniform(1.0, 20.0, len(pos)))
    sums = obstacle_sums(domain.kind)
    assert sums[-1, -1, -1] == int(np.sum(domain.kind == OBSTACLE))
    marched = obstacle_sums(np.full_like(domain.kind, OBSTACLE))  # no box is clear: every line marched
    for z in (0.45, 0.5, 1.0, 1.55):
        fast = concentration_plane(z, grid.planar().shape, filaments, domain.kind, 0.1, sums=sums)
        np.testing.assert_array_equal(fast, concentration_plane(z, grid.planar().shape, filaments, domain.kind,
                                                                0.1, sums=marched))
        assert fast.max() > 0


def test_release_placement_reads_the_cells_that_grid_cell_of_gives():
    room = small_room([((1.9, 0.0, 0.0), (2.1, 1.8, 2.0))])
    grid = room.grid3d
    domain = DispersionDomain.build(room, FlowField(np.zeros(grid.shape + (3,)), grid, np.ones(grid.shape, bool)))
    rng = np.random.default_rng(0)
    pts = rng.uniform(-0.2, 1.1, size=(20000, 3)) * np.asarray(grid.extent)
    pts[:64] = np.asarray(grid.extent) * rng.integers(0, 2, (64, 3))  # faces and corners of the room
    pts[64:500, 0] = np.round(pts[64:500, 0], 1)  # on cell faces
    idx = grid.cell_of(pts)
    ok = grid.index_in_range(idx)
    ok[ok] = domain.kind[tuple(idx[ok].T)] == FREE
    np.testing.assert_array_equal(_free_points(pts, domain.kind, grid.resolution), ok)
    assert 0.3 < ok.mean() < 0.9


def test_plume_widths_match_prediction():
    out = plume_widths(1.0, 1e-3)
    assert max(out["width_error"]) <= 0.10
    assert max(out["centre_error"]) <= 0.1 * min(out["predicted_width"])
