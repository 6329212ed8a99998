import numpy as np
import pytest

from smelldiff.flow.backends import BuiltinFlow, PotentialFlow, UniformFlow
from smelldiff.flow.field import FlowField, FlowFileError, load_flow
from smelldiff.world import Grid, load_room, occupancy_3d


def linear_flow():
    g = Grid.for_extent((2.0, 1.0), 0.1)
    c = g.cell_centres()
    vel = np.stack([c[..., 0] + 2 * c[..., 1], -c[..., 0]], axis=-1)
    return FlowField(vel, g, np.ones(g.shape, dtype=bool), {"backend": "test"})


def test_sampling_speed_direction_disc_mean():
    f = linear_flow()
    p = np.array([[0.33, 0.41], [1.2, 0.77]])
    np.testing.assert_allclose(f.sample(p), np.stack([p[:, 0] + 2 * p[:, 1], -p[:, 0]], axis=1))
    np.testing.assert_allclose(f.speed(), np.linalg.norm(f.velocity, axis=-1))
    np.testing.assert_allclose(f.direction()[3, 4], np.arctan2(f.velocity[3, 4, 1], f.velocity[3, 4, 0]))
    # a disc centred on a cell centre, away from the edges: a linear field's mean is its centre value
    centre = np.array([1.05, 0.55])
    np.testing.assert_allclose(f.disc_mean(centre, 0.3), f.sample(centre), atol=1e-12)
    f.fluid[:] = False
    assert np.isnan(f.disc_mean(centre, 0.3)).all()


def test_save_load_round_trip_and_corrupt_files(tmp_path):
    f = linear_flow()
    path = f.save(tmp_path / "f.npz")
    g = load_flow(path)
    np.testing.assert_array_equal(g.velocity, f.velocity)
    assert g.meta == f.meta and g.grid == f.grid
    (tmp_path / "bad.npz").write_bytes(b"garbage")
    with pytest.raises(FlowFileError, match="not a readable flow file"):
        load_flow(tmp_path / "bad.npz")
    with pytest.raises(FlowFileError, match="does not exist"):
        load_flow(tmp_path / "missing.npz")


def test_builtin_flow_is_cached(tmp_path, monkeypatch):
    monkeypatch.setenv("SMELLDIFF_CACHE", str(tmp_path))
    room = load_room("reference_room")
    backend = BuiltinFlow(speed=0.5)
    first = backend.solve(room)
    files = list((tmp_path / "flow").glob("*.npz"))
    assert len(files) == 1
    second = backend.solve(room)
    np.testing.assert_array_equal(first.velocity, second.velocity)
    assert second.meta["residuals"] == first.meta["residuals"]
    files[0].write_bytes(b"corrupt")  # a corrupt cache entry is recomputed, not fatal
    third = backend.solve(room)
    np.testing.assert_allclose(third.velocity, first.velocity)


def test_damaged_or_unwritable_cache_entries_never_stop_a_run(tmp_path, monkeypatch):
    import json
    import warnings

    monkeypatch.setenv("SMELLDIFF_CACHE", str(tmp_path / "cache"))
    room = load_room("planning_map")
    backend = PotentialFlow(speed=0.5)
    first = backend.solve(room)
    (entry,) = (tmp_path / "cache" / "flow").glob("*.npz")
    for damage in ("header", "folder"):
        if entry.is_file():
            entry.unlink()
        if damage == "header":  # a zip that unzips, with a header that is not an object
            np.savez(entry, header=np.array(json.dumps([])), velocity=first.velocity, fluid=first.fluid)
        else:
            entry.mkdir()
        again = backend.solve(room)
        np.testing.assert_allclose(again.velocity, first.velocity)
        assert entry.is_file()  # replaced by a good entry
    blocked = tmp_path / "a_file"
    blocked.write_text("")
    monkeypatch.setenv("SMELLDIFF_CACHE", str(blocked))  # no folder can be made here
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        uncached = backend.solve(room)
    np.testing.assert_allclose(uncached.velocity, first.velocity)
    assert any("could not be written" in str(w.message) for w in caught)


def test_uniform_flow_and_extrusion():
    room = load_room("planning_map")
    f = UniformFlow((0.3, -0.1)).solve(room)
    assert np.allclose(f.velocity[f.fluid], [0.3, -0.1]) and np.all(f.velocity[~f.fluid] == 0)
    occ3 = occupancy_3d(room, walls=False)
    f3 = f.extruded(room.grid3d, ~occ3)
    assert f3.velocity.shape == room.grid3d.shape + (3,)
    np.testing.assert_allclose(f3.sample(np.array([[5.0, 3.0, 2.0]])), [[0.3, -0.1, 0.0]])
