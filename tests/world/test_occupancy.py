import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from smelldiff.world import Grid, PlanningMaps, clearance_map, inflate, inflation_cells, load_room
from smelldiff.world.occupancy import free_components, occupancy_3d, rasterize_boxes

grids = arrays(np.bool_, st.tuples(st.integers(1, 12), st.integers(1, 12)), elements=st.booleans())


def brute_distance(occ):
    occupied = np.argwhere(occ)
    cells = np.argwhere(np.ones_like(occ))
    if len(occupied) == 0:
        return np.full(occ.shape, np.inf)
    d = np.sqrt(((cells[:, None, :] - occupied[None, :, :]) ** 2).sum(-1)).min(1)
    return d.reshape(occ.shape)


@given(occ=grids, n=st.integers(0, 4))
@settings(max_examples=150, deadline=None)
def test_inflation_matches_brute_force(occ, n):
    expected = brute_distance(occ) <= n if n > 0 else occ
    np.testing.assert_array_equal(inflate(occ, n), expected)


@given(occ=grids, r=st.sampled_from([0.05, 0.1, 0.25]))
@settings(max_examples=150, deadline=None)
def test_clearance_matches_brute_force(occ, r):
    np.testing.assert_allclose(clearance_map(occ, r), brute_distance(occ) * r, rtol=1e-12)


def test_inflation_rounds_radius_up():
    assert inflation_cells(0.25, 0.1) == 3
    assert inflation_cells(0.3, 0.1) == 3
    assert inflation_cells(0.31, 0.1) == 4
    assert inflation_cells(0.0, 0.1) == 0


def test_box_raster_aligned_and_unaligned():
    g = Grid.for_extent((2.0, 1.0), 0.1)
    aligned = rasterize_boxes(np.array([[[0.5, 0.2], [0.8, 0.6]]]), g)
    assert aligned.sum() == 3 * 4
    assert aligned[2:6, 5:8].all()
    unaligned = rasterize_boxes(np.array([[[0.55, 0.21], [0.81, 0.6]]]), g)
    assert unaligned[2:6, 5:9].all() and unaligned.sum() == 4 * 4  # any overlap counts


def test_planning_maps_of_reference_room():
    room = load_room("reference_room")
    maps = PlanningMaps(room)
    assert maps.occupancy[0].all() and maps.occupancy[:, -1].all()  # walls
    assert maps.occupancy[24:36, 40:50].all() and maps.occupancy[24:36, 40:50].sum() == 120
    assert maps.inflation == 3
    assert maps.clearance[30, 20] == 0.1 * np.sqrt(min(((30 - y) ** 2 + (20 - x) ** 2)
                                                       for y in range(24, 36) for x in range(40, 50)))
    _, count = free_components(~maps.inflated)
    assert count == 1
    occ3 = occupancy_3d(room)
    assert occ3.shape == (30, 60, 100)
    assert occ3[1:15, 24:36, 40:50].all() and not occ3[15:-1, 24:36, 40:50].any()
