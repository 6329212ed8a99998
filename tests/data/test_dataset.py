import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import torch
from lightning.fabric.utilities.data import _set_sampler_epoch as set_sampler_epoch

from smelldiff.data.expert import ExpertConfig, make_layout, resample_route
from smelldiff.data.generate import DatasetSpec, dataset_spec, generate
from smelldiff.data.store import DatasetFileError, load_dataset
from smelldiff.diffusion.datamodule import ProceduralDataModule, layout_batches, split_layouts
from smelldiff.diffusion.inputs import adapt_concentration
from smelldiff.world import path_valid
from smelldiff.world.frame import from_normalised, to_normalised
from smelldiff.world.segments import segment_valid

TINY = {"trajectories_per_layout": 20}


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tiny")
    manifest = generate(folder, n_layouts=6, seed=0, expert=TINY, shard_size=3, workers=1, progress=False)
    return folder, manifest


def test_every_trajectory_is_valid_and_anchored(tiny):
    folder, manifest = tiny
    _, arrays = load_dataset(folder)
    assert manifest["counts"]["trajectories"] == len(arrays["paths"]) == 120
    for k, path in enumerate(arrays["paths"]):
        slot = int(np.flatnonzero(arrays["layout_index"] == arrays["layout"][k])[0])
        assert path_valid(arrays["inflated"][slot], 0.1, path)
        assert np.linalg.norm(path[0] - path[-1]) >= 3.0 - 1e-6
    assert set(np.unique(arrays["planner"])) == {0, 1}


def test_generation_is_deterministic_and_resumable(tiny, tmp_path):
    import time

    folder, manifest = tiny
    time.sleep(2.1)  # zip timestamps differ from the first run; the data set hash must not
    again = generate(tmp_path, n_layouts=6, seed=0, expert=TINY, shard_size=3, workers=1, progress=False)
    assert again["dataset_hash"] == manifest["dataset_hash"]
    (tmp_path / "shard_0001.npz").unlink()  # an interrupted run: finished shards are kept
    resumed = generate(tmp_path, n_layouts=6, seed=0, expert=TINY, shard_size=3, workers=1, progress=False)
    assert resumed["reused_shards"] == 1 and resumed["dataset_hash"] == manifest["dataset_hash"]
    other = generate(tmp_path / "b", n_layouts=6, seed=1, expert=TINY, shard_size=3, workers=1, progress=False)
    assert other["dataset_hash"] != manifest["dataset_hash"]


def test_corrupt_shard_is_detected(tiny, tmp_path):
    folder, _ = tiny
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(folder, copy)
    data = bytearray((copy / "shard_0000.npz").read_bytes())
    data[100] ^= 0xFF
    (copy / "shard_0000.npz").write_bytes(bytes(data))
    with pytest.raises(DatasetFileError, match="SHA-256 does not match"):
        load_dataset(copy)
    with pytest.raises(DatasetFileError, match="manifest.json missing"):
        load_dataset(tmp_path / "nothing")


def test_layout_without_a_far_pair_is_skipped_not_hung():
    sample = make_layout(0, 0, ExpertConfig(size=(2.0, 1.5, 1.0), trajectories_per_layout=5))
    assert sample.skipped and len(sample.paths) == 0


def test_resample_keeps_corners_and_validity():
    route = np.array([[0.5, 0.5], [4.5, 0.5], [4.5, 2.5], [1.5, 2.5]])
    out = resample_route(route, 32)
    assert out.shape == (32, 2)
    for corner in route:
        assert np.min(np.linalg.norm(out - corner, axis=1)) < 1e-12
    occ = np.zeros((30, 50), dtype=bool)
    occ[8:20, 8:40] = True  # the route wraps around this block
    assert path_valid(occ, 0.1, route) and path_valid(occ, 0.1, out)
    assert segment_valid(occ, 0.1, out[0], out[1])


def test_datamodule_splits_by_layout_and_shapes(tiny):
    folder, manifest = tiny
    for size in [(60, 100), (64, 64)]:
        dm = ProceduralDataModule(str(folder), map_size=size, val_fraction=0.34, batch_size=8)
        dm.setup()
        assert not set(dm.train_layouts) & set(dm.val_layouts)
        batch = next(iter(dm.train_dataloader()))
        assert batch["x0"].shape == (8, 32, 2) and batch["maps"].shape[1:] == (3, *size)
        assert batch["map_index"].shape == (8,) and int(batch["map_index"].max()) == len(batch["maps"]) - 1
        assert torch.all(batch["x0"].abs() <= 1) and torch.equal(batch["start"], batch["x0"][:, 0])
        counts = dm.counts()
        assert counts["dataset_hash"] == manifest["dataset_hash"]
        assert counts["train_trajectories"] + counts["val_trajectories"] == 120


def test_reflection_augmentation_keeps_paths_valid(tiny):
    folder, _ = tiny
    dm = ProceduralDataModule(str(folder), map_size=(60, 100), val_fraction=0.34, batch_size=8, augment=True,
                              group_size=4)
    dm.setup()
    flips = set()
    for batch in dm.train_dataloader():
        for x0, row in zip(batch["x0"], batch["map_index"], strict=True):
            occ = batch["maps"][row, 2].numpy() > 0.5  # the (flipped) uninflated occupancy
            assert path_valid(occ, 0.1, from_normalised(x0.numpy(), dm.extent))
    for epoch in range(4):
        keys = dm.train_dataloader().batch_sampler.sampler
        keys.set_epoch(epoch)
        flips |= {f for _, f in keys.keys()}
    assert len(flips) > 1  # reflections are drawn


def test_layout_batches_cover_each_trajectory_once_and_repeat_per_epoch(tiny):
    folder, _ = tiny
    dm = ProceduralDataModule(str(folder), map_size=(60, 100), val_fraction=0.34, batch_size=8, augment=True,
                              group_size=4)
    dm.setup()
    loader = dm.train_dataloader()
    set_sampler_epoch(loader, 3)  # what Lightning calls before each epoch
    sampler = loader.batch_sampler
    first = list(sampler)
    indices = [i for batch in first for i, _ in batch]
    assert sorted(indices) == list(range(len(dm.train_set)))
    slots = dm.train_set.slot.numpy()
    for batch in first:  # groups of one layout with one reflection
        for k in range(0, len(batch), 4):
            group = batch[k:k + 4]
            assert len({int(slots[i]) for i, _ in group}) == 1 and len({f for _, f in group}) == 1
    again = layout_batches(dm.train_set.slot, 8, 4, True, True, dm.seed, drop_last=True)
    again.sampler.set_epoch(3)
    assert list(again) == first  # a resumed run draws the same batches
    set_sampler_epoch(loader, 4)
    assert list(sampler) != first  # ... and every epoch others
    batch = dm.train_set.collate([dm.train_set[key] for key in first[0]])
    assert batch["maps"].shape[0] == len({(int(slots[i]), f) for i, f in first[0]})  # one map per (layout, flip)
    assert batch["maps"].shape[0] < len(first[0])


def test_ranks_take_disjoint_shares_of_whole_batches():
    from smelldiff.diffusion.datamodule import LayoutGroupSampler

    slots = np.repeat(np.arange(10), 13)  # 130 trajectories of 10 layouts
    whole = LayoutGroupSampler(slots, 4, True, True, seed=5, block=8)
    whole.set_epoch(2)
    everything = list(whole)
    shares = []
    for rank in (0, 1):
        sampler = LayoutGroupSampler(slots, 4, True, True, seed=5, block=8, replicas=(2, rank))
        sampler.set_epoch(2)
        shares.append(list(sampler))
        assert len(shares[-1]) == len(sampler) == 64  # 8 batches of 8 each: 130 // 16 rounds
    assert set(shares[0]).isdisjoint(shares[1])
    blocks = [everything[b * 8:(b + 1) * 8] for b in range(16)]
    assert shares[0] == [k for b in blocks[0::2] for k in b] and shares[1] == [k for b in blocks[1::2] for k in b]
    assert len(set(shares[0]) | set(shares[1])) == 128  # all but the 2 keys beyond the last round


def test_frame_and_adapter():
    xy = np.array([[0.0, 0.0], [10.0, 6.0], [5.0, 3.0]])
    np.testing.assert_allclose(to_normalised(xy, [10, 6]), [[-1, -1], [1, 1], [0, 0]])
    np.testing.assert_allclose(from_normalised(to_normalised(xy, [10, 6]), [10, 6]), xy)
    a = adapt_concentration(np.array([[0.0, 1.0], [3.0, 0.5]]))
    assert a.max() == 1.0 and a.min() == 0.0
    train, val = split_layouts(np.arange(10), 0.2, 0)
    assert len(val) == 2 and not set(train) & set(val)


def test_generate_command_composes_the_data_config(tmp_path):
    # the documented entry point, on the committed tiny config cut to two layouts
    out = tmp_path / "cli"
    subprocess.run([sys.executable, "-m", "smelldiff.data.generate", "data=procedural_tiny", f"data.out_dir={out}",
                    "data.n_layouts=2", f"hydra.run.dir={tmp_path / 'run'}"], check=True, capture_output=True,
                   cwd=Path(__file__).resolve().parents[2])
    manifest = json.loads((out / "manifest.json").read_text())
    spec = replace(dataset_spec("procedural_tiny"), out_dir=str(tmp_path / "api"), n_layouts=2, workers=1)
    assert spec.out_dir.endswith("api") and dataset_spec("procedural_tiny").out_dir == "data/procedural_tiny"
    direct = spec.generate(progress=False)
    assert manifest["counts"]["layouts"] == 2 and manifest["dataset_hash"] == direct["dataset_hash"]


def damage_compressed_data(path):
    """Flip bytes inside the last compressed member of an .npz (the zip directory stays intact): reading
    it raises zlib.error, not a zip error."""
    import zipfile

    with zipfile.ZipFile(path) as z:
        info = z.infolist()[-1]
    data = bytearray(path.read_bytes())
    start = info.header_offset + 30 + len(info.filename) + len(info.extra)
    for k in range(start + 8, min(start + 40, start + info.compress_size)):
        data[k] ^= 0xFF
    path.write_bytes(bytes(data))


def test_a_damaged_shard_is_detected_and_regenerated(tiny, tmp_path):
    import shutil

    folder, manifest = tiny
    copy = tmp_path / "copy"
    shutil.copytree(folder, copy)
    shard = copy / manifest["shards"][0]["file"]
    damage_compressed_data(shard)
    again = generate(copy, n_layouts=6, seed=0, expert=TINY, shard_size=3, workers=1, progress=False)
    assert again["dataset_hash"] == manifest["dataset_hash"] and again["reused_shards"] == 1  # the other one


def test_prepare_remakes_a_damaged_shard_instead_of_failing_every_later_run(tmp_path):
    import warnings

    spec = replace(dataset_spec("procedural_tiny"), out_dir=str(tmp_path / "spec"), n_layouts=2, workers=1,
                   shard_size=1)
    first = spec.prepare(progress=False)
    assert spec.prepare(progress=False) is None  # intact: left alone
    damage_compressed_data(tmp_path / "spec" / first["shards"][1]["file"])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        again = spec.prepare(progress=False)
    assert any("1 shard(s) missing or damaged" in str(w.message) for w in caught)
    assert again["dataset_hash"] == first["dataset_hash"] and again["reused_shards"] == 1
    assert spec.prepare(progress=False) is None


def test_a_damaged_cache_entry_is_removed_and_recomputed(tmp_path, monkeypatch):
    from smelldiff.flow.backends import UniformFlow
    from smelldiff.world import load_room

    monkeypatch.setenv("SMELLDIFF_CACHE", str(tmp_path / "cache"))
    room = load_room("reference_room")
    from smelldiff.cache import cached, config_key
    from smelldiff.flow.field import load_flow

    flow = UniformFlow().solve(room)
    key = config_key("test", room.to_dict())
    first = cached("flow", key, lambda: flow, load_flow)
    path = tmp_path / "cache" / "flow" / f"{key}.npz"
    damage_compressed_data(path)
    calls = []
    again = cached("flow", key, lambda: calls.append(1) or flow, load_flow)
    assert calls == [1] and np.array_equal(again.velocity, first.velocity)  # recomputed, not crashed
    assert load_flow(path).velocity.shape == first.velocity.shape  # and the entry rewritten whole


def test_a_data_set_made_from_other_settings_is_regenerated(tiny, tmp_path):
    import json
    import shutil

    folder, manifest = tiny
    copy = tmp_path / "copy"
    shutil.copytree(folder, copy)
    spec = DatasetSpec("tiny", str(copy), n_layouts=4, seed=0, shard_size=3, workers=1, expert=TINY, val_fraction=0.34)
    dm = ProceduralDataModule(spec)
    dm.prepare_data()  # the manifest says 6 layouts: not this data set
    assert json.loads((copy / "manifest.json").read_text())["n_layouts"] == 4
    same = ProceduralDataModule(replace(spec, out_dir=str(folder), n_layouts=6))
    before = (folder / "manifest.json").stat().st_mtime_ns
    same.prepare_data()  # matching key: left alone
    assert (folder / "manifest.json").stat().st_mtime_ns == before


def test_a_cache_entry_of_another_setting_is_not_used(tmp_path, monkeypatch):
    import shutil

    from smelldiff.cache import cached
    from smelldiff.flow.backends import UniformFlow
    from smelldiff.flow.field import load_flow
    from smelldiff.world import load_room

    monkeypatch.setenv("SMELLDIFF_CACHE", str(tmp_path / "cache"))
    room = load_room("reference_room")
    east, north = UniformFlow((0.5, 0.0)).solve(room), UniformFlow((0.0, 0.5)).solve(room)
    cached("flow", "east", lambda: east, load_flow)
    folder = tmp_path / "cache" / "flow"
    shutil.copy(folder / "east.npz", folder / "north.npz")  # a valid entry, filed under another key
    got = cached("flow", "north", lambda: north, load_flow)
    assert np.array_equal(got.velocity, north.velocity) and load_flow(folder / "north.npz").meta["cache_key"] == "north"
