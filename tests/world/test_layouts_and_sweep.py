import numpy as np
import pytest

from smelldiff.world import (
    PlanningMaps,
    load_room,
    path_valid,
    procedural_room,
    sample_linear,
    serpentine_path,
)
from smelldiff.world.occupancy import free_components


@pytest.mark.parametrize("kind", ["scattered", "cluttered"])
def test_procedural_layouts_connected_and_seeded(kind):
    for seed in range(4):
        room = procedural_room(kind, seed)
        maps = PlanningMaps(room)
        _, count = free_components(~maps.inflated)
        assert count == 1
        assert len(room.obstacles) > 0
    a, b = procedural_room(kind, 7), procedural_room(kind, 7)
    assert a.to_dict() == b.to_dict()
    assert procedural_room(kind, 8).to_dict() != a.to_dict()


def test_cluttered_is_denser_than_scattered():
    s = np.mean([PlanningMaps(procedural_room("scattered", i), walls=False).occupancy.mean() for i in range(5)])
    c = np.mean([PlanningMaps(procedural_room("cluttered", i), walls=False).occupancy.mean() for i in range(5)])
    assert c > s > 0.05


def test_bad_layout_kind():
    with pytest.raises(ValueError, match="unknown"):
        procedural_room("maze", 0)


@pytest.mark.parametrize("world", ["planning_map", "reference_room", "arena"])
def test_serpentine_sweep_stays_in_free_space(world):
    room = load_room(world)
    maps = PlanningMaps(room)
    path = serpentine_path(room, lane_spacing=0.5, height=0.5)
    assert path.shape[1] == 3 and np.all(path[:, 2] == 0.5)
    assert path_valid(maps.inflated, room.resolution, path[:, :2])
    # lanes every 0.5 m: the sweep visits rows across the whole free height of the room
    ys = np.unique(np.round(path[:, 1], 6))
    free_rows = np.flatnonzero((~maps.inflated).any(axis=1))
    assert ys.min() <= (free_rows.min() + 0.5) * room.resolution + 0.5
    assert ys.max() >= (free_rows.max() + 0.5) * room.resolution - 0.5


def test_sweep_margin_and_errors():
    room = load_room("reference_room")
    wide = serpentine_path(room, margin=0.3)
    maps = PlanningMaps(room)
    assert sample_linear(maps.clearance, maps.grid, wide[:, :2]).min() >= 0.25 + 0.3 - 1e-9
    with pytest.raises(ValueError, match="height"):
        serpentine_path(room, height=5.0)
    with pytest.raises(ValueError, match="lane_spacing"):
        serpentine_path(room, lane_spacing=0)
