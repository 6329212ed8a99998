import numpy as np
import pytest
import yaml

from smelldiff.world import WorldFileError, committed_worlds, load_room, room_from_dict


def base_world(**overrides):
    data = {
        "name": "t",
        "size": [4.0, 3.0, 2.0],
        "resolution": 0.1,
        "obstacles": [{"min": [1.0, 1.0, 0.0], "max": [2.0, 2.0, 1.0]}],
        "inlets": [{"wall": "west", "span": [0.5, 1.5], "z": [0.0, 2.0]}],
        "outlets": [{"wall": "east", "span": [0.5, 1.5]}],
    }
    data.update(overrides)
    return data


def test_committed_worlds_load():
    names = committed_worlds()
    assert {"planning_map", "reference_room", "arena"} <= set(names)
    arena = load_room("arena")
    assert arena.grid2d.shape == (160, 240)
    ref = load_room("reference_room")
    assert ref.grid3d.shape == (30, 60, 100)
    np.testing.assert_allclose(ref.obstacles[0].min, [4.0, 2.4, 0.0])


def test_round_trip_through_dict(tmp_path):
    room = load_room("planning_map")
    path = tmp_path / "copy.yaml"
    path.write_text(yaml.safe_dump(room.to_dict()))
    again = load_room(path)
    assert again.to_dict() == room.to_dict()
    assert again.content_hash() == room.content_hash()


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"colour": "red"}, "colour"),
        ({"obstacles": [{"min": [3.5, 1.0, 0.0], "max": [4.5, 2.0, 1.0]}]}, "obstacles[0]"),
        ({"obstacles": [{"min": [1.0, 1.0, 0.0], "max": [2.0, 2.0, 1.0], "mass": 3}]}, "obstacles[0]"),
        ({"resolution": 0.3}, "resolution"),
        ({"inlets": [{"wall": "up", "span": [0.5, 1.5]}]}, "inlets[0].wall"),
        ({"outlets": [{"wall": "north", "span": [0.5, 9.0]}]}, "outlets[0].span"),
        ({"size": [4.0, 3.0]}, "size"),
        ({"robot_radius": -1.0}, "robot_radius"),
    ],
)
def test_invalid_worlds_name_the_key(overrides, key):
    with pytest.raises(WorldFileError, match=key.replace("[", r"\[").replace("]", r"\]")):
        room_from_dict(base_world(**overrides), "test.yaml")


def test_missing_required_key():
    data = base_world()
    del data["resolution"]
    with pytest.raises(WorldFileError, match="resolution"):
        room_from_dict(data)


def test_unknown_world_and_bad_files(tmp_path):
    with pytest.raises(WorldFileError, match="no such committed world"):
        load_room("atlantis")
    with pytest.raises(WorldFileError, match="does not exist"):
        load_room(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    with pytest.raises(WorldFileError, match="not valid YAML"):
        load_room(bad)
    twice = tmp_path / "twice.yaml"  # a second obstacles: would silently drop the first list (a wall)
    twice.write_text("name: twice\nsize: [4, 3, 2]\nresolution: 0.1\n"
                     "obstacles: [{min: [1, 0, 0], max: [2, 3, 2]}]\nobstacles: []\n")
    with pytest.raises(WorldFileError, match="twice.yaml: not valid YAML \\(duplicate key 'obstacles'"):
        load_room(twice)
