"""LightningDataModule over a procedural data set, split by layout.

A batch: ``x0`` (B, 32, 2) normalised waypoints, ``start`` and ``goal`` (B, 2), ``maps`` (G, K, H, W)
= the model's map inputs (:mod:`smelldiff.diffusion.inputs`) at the model's resolution, one per
distinct (layout, reflection) of the batch, and ``map_index`` (B,) naming each request's map row.

Batches are drawn by :func:`layout_batches`: ``group_size`` trajectories of one layout per
group, so a map encoder runs once per group rather than once per trajectory. Augmentation reflects
layout and paths in x and/or y (valid: the grid is symmetric under those flips), one reflection
per group, drawn in the sampler from a generator seeded by (seed, epoch): the same batches in
every worker set-up and after a resume. The training loader (:class:`ResumableLoader`) records how
many batches of its epoch it has handed out, so a run resumed from a mid-epoch checkpoint trains on
the rest of that epoch's batches instead of starting the epoch again.
"""

from __future__ import annotations

from pathlib import Path

import lightning as L
import numpy as np
import torch
from torch.utils.data import BatchSampler, DataLoader, Dataset, Sampler

from smelldiff.data.generate import DatasetSpec
from smelldiff.data.store import load_dataset
from smelldiff.diffusion.inputs import PAPER_INPUTS, map_tensor
from smelldiff.world.frame import to_normalised


class TrajectoryDataset(Dataset):
    """Item ``(i, flip)``: trajectory i reflected in x when bit 0 of ``flip`` is set, in y when bit 1 is."""

    def __init__(self, paths: np.ndarray, layout: np.ndarray, maps: torch.Tensor, layout_ids: np.ndarray,
                 extent: np.ndarray):
        self.x0 = torch.from_numpy(to_normalised(paths, extent).astype(np.float32))
        slot = {int(k): i for i, k in enumerate(layout_ids)}
        self.slot = torch.tensor([slot[int(k)] for k in layout], dtype=torch.long)
        self.layout = torch.from_numpy(layout.astype(np.int64))
        self.maps = maps

    def __len__(self) -> int:
        return len(self.x0)

    def __getitem__(self, key) -> dict:
        i, flip = key if isinstance(key, tuple) else (key, 0)
        x0 = self.x0[i].clone()
        if flip & 1:
            x0[:, 0] = -x0[:, 0]
        if flip & 2:
            x0[:, 1] = -x0[:, 1]
        return {"x0": x0, "start": x0[0].clone(), "goal": x0[-1].clone(), "slot": int(self.slot[i]),
                "flip": int(flip), "layout": self.layout[i]}

    def map_of(self, slot: int, flip: int) -> torch.Tensor:
        """Map inputs (K, H, W) of layout row ``slot`` under reflection ``flip``."""
        m = self.maps[slot]
        dims = [d for bit, d in ((1, -1), (2, -2)) if flip & bit]
        return m.flip(dims) if dims else m

    def collate(self, items: list[dict]) -> dict:
        """Stack items; one map per distinct (layout, reflection), in order of first appearance."""
        keys = list(dict.fromkeys((it["slot"], it["flip"]) for it in items))
        row = {k: r for r, k in enumerate(keys)}
        return {"x0": torch.stack([it["x0"] for it in items]), "start": torch.stack([it["start"] for it in items]),
                "goal": torch.stack([it["goal"] for it in items]),
                "layout": torch.stack([it["layout"] for it in items]),
                "maps": torch.stack([self.map_of(*k) for k in keys]),
                "map_index": torch.tensor([row[(it["slot"], it["flip"])] for it in items], dtype=torch.long)}


class LayoutGroupSampler(Sampler):
    """One epoch's (index, flip) keys in groups of up to ``group_size`` trajectories of one layout:
    a layout's trajectories are shuffled and cut into groups, the groups are shuffled (each with one
    reflection when ``augment``) and concatenated; every trajectory appears once. ``shuffle=False``
    keeps data-set order; ``reshuffle=False`` draws the same order every epoch (validation:
    comparable losses over a subset that spans all layouts). Batches are consecutive runs of keys
    (:func:`layout_batches`), so a batch is made of whole groups when its size is a multiple of
    ``group_size``. Under distributed training each rank iterates its own disjoint share of whole
    batches (:meth:`shard`), so Lightning's sampler replacement is off (``use_distributed_sampler:
    false`` in the DDP trainer configs)."""

    def __init__(self, slots: torch.Tensor, group_size: int = 1, augment: bool = False, shuffle: bool = True,
                 seed: int = 0, reshuffle: bool = True, block: int = 1, replicas: tuple[int, int] | None = None):
        if group_size < 1 or block < 1:
            raise ValueError(f"group_size and block must be >= 1, got {group_size} and {block}")
        self.slots = np.asarray(slots)
        self.group_size, self.augment, self.shuffle, self.seed = int(group_size), augment, shuffle, int(seed)
        self.reshuffle = reshuffle
        self.block = int(block)  # keys per batch: a rank's share is made of whole batches
        self._replicas = replicas  # (world size, rank); None: torch.distributed's, when it runs
        self.epoch = 0
        self.skip = 0  # leading keys the next iteration leaves out (a resumed epoch), then reset

    def replicas(self) -> tuple[int, int]:
        """(world size, rank) this sampler shards for: (1, 0) outside distributed training."""
        if self._replicas is not None:
            return self._replicas
        import torch.distributed as dist

        if dist.is_available() and dist.is_initialized():
            return dist.get_world_size(), dist.get_rank()
        return 1, 0

    def shard(self, keys: list) -> list:
        """This rank's share of an epoch's keys: with W ranks, rank r takes blocks (batches) r, r + W,
        ...; every rank takes the same number of whole blocks, and the few keys beyond the last
        round of W blocks are left out of the epoch (a different few each epoch when shuffled). The
        shares are disjoint and, on one process, the share is every key."""
        world, rank = self.replicas()
        if world == 1:
            return keys
        rounds = len(keys) // (self.block * world)
        return [k for b in range(rank, rounds * world, world) for k in keys[b * self.block:(b + 1) * self.block]]

    def set_epoch(self, epoch: int) -> None:
        """Called by Lightning before each epoch (through ``batch_sampler.sampler``)."""
        if self.reshuffle:
            self.epoch = int(epoch)

    def keys(self) -> list[tuple[int, int]]:
        """This epoch's keys, in order."""
        if not self.shuffle:
            return [(int(i), 0) for i in range(len(self.slots))]
        rng = np.random.default_rng([self.seed, self.epoch])
        groups = []
        for slot in np.unique(self.slots):
            members = rng.permutation(np.flatnonzero(self.slots == slot))
            groups += [members[k:k + self.group_size] for k in range(0, len(members), self.group_size)]
        order = rng.permutation(len(groups))
        flips = rng.integers(0, 4, size=len(groups)) if self.augment else np.zeros(len(groups), dtype=int)
        return [(int(i), int(flips[g])) for g in order for i in groups[g]]

    def __iter__(self):
        first, self.skip = self.skip, 0
        return iter(self.shard(self.keys())[first:])

    def __len__(self) -> int:
        world, _ = self.replicas()
        return len(self.slots) if world == 1 else len(self.slots) // (self.block * world) * self.block


def layout_batches(slots: torch.Tensor, batch_size: int, group_size: int = 1, augment: bool = False,
                   shuffle: bool = True, seed: int = 0, drop_last: bool = False,
                   reshuffle: bool = True, shard_block: int | None = None) -> BatchSampler:
    """Batches of ``batch_size`` keys of a :class:`LayoutGroupSampler` (torch's BatchSampler: Lightning
    sets the epoch of its ``sampler`` before each epoch); ranks share the keys in blocks of
    ``shard_block`` (None: whole batches)."""
    if batch_size < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size}")
    block = int(batch_size if shard_block is None else shard_block)
    return BatchSampler(LayoutGroupSampler(slots, group_size, augment, shuffle, seed, reshuffle, block),
                        int(batch_size), drop_last)


class ResumableLoader(DataLoader):
    """A DataLoader over :func:`layout_batches` whose state (Lightning's ``state_dict`` /
    ``load_state_dict`` protocol, saved in every checkpoint) is the epoch and the number of its
    batches handed out so far. Restored, the next iteration of that epoch leaves those batches out.
    Lightning fetches nothing ahead from a loader of known length, so the count at a checkpoint is
    exactly the batches trained on."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._served, self._resume = 0, None

    def __iter__(self):
        sampler, self._served = self.batch_sampler.sampler, 0
        resume, self._resume = self._resume, None
        if resume is not None and resume["epoch"] == sampler.epoch and 0 < resume["batches"] < len(self):
            self._served = resume["batches"]
            sampler.skip = self._served * self.batch_sampler.batch_size
        for batch in super().__iter__():
            self._served += 1
            yield batch

    def state_dict(self) -> dict:
        return {"epoch": int(self.batch_sampler.sampler.epoch), "batches": int(self._served)}

    def load_state_dict(self, state: dict) -> None:
        self._resume = {"epoch": int(state["epoch"]), "batches": int(state["batches"])}


def split_layouts(layout_ids: np.ndarray, val_fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Disjoint train / val layout ids (a seeded permutation; at least one of each)."""
    ids = np.array(sorted(set(int(i) for i in layout_ids)))
    perm = np.random.default_rng(seed).permutation(ids)
    n_val = min(max(1, int(round(val_fraction * len(ids)))), len(ids) - 1)
    return np.sort(perm[n_val:]), np.sort(perm[:n_val])


class ProceduralDataModule(L.LightningDataModule):
    """Loader over one procedural data set (``conf/loader/*.yaml``). ``dataset`` is its
    :class:`~smelldiff.data.generate.DatasetSpec` (``prepare_data`` generates or completes the set
    when ``out_dir`` holds none, or one made from other generation settings) or the folder of an
    existing set (then ``val_fraction`` is required and the split seed is the set's own).
    ``map_size`` (H, W) and ``map_inputs`` are the model's map input (v1: (60, 100), v3: (64, 64);
    v1 / v3 read the paper's three channels). ``group_size`` trajectories of one layout form a
    group of a training batch (:func:`layout_batches`)."""

    def __init__(self, dataset: DatasetSpec | str | Path, map_size=(60, 100), batch_size: int = 256,
                 augment: bool = True, num_workers: int = 0, map_inputs=PAPER_INPUTS, group_size: int = 1,
                 val_fraction: float | None = None):
        super().__init__()
        self.spec = dataset if isinstance(dataset, DatasetSpec) else None
        if self.spec is None and val_fraction is None:
            raise ValueError(f"data set folder {dataset}: give val_fraction (or pass its DatasetSpec)")
        self.out_dir = Path(self.spec.out_dir if self.spec else dataset)
        self.val_fraction = float(self.spec.val_fraction if val_fraction is None else val_fraction)
        self.map_size = tuple(map_size)
        self.map_inputs = tuple(map_inputs)
        self.batch_size = batch_size
        self.group_size = group_size
        self.augment = augment
        self.num_workers = num_workers
        self.seed = self.spec.seed if self.spec else None  # a folder's: read from its manifest in setup
        self.manifest = None
        self._train_loader: ResumableLoader | None = None
        self._train_state: dict | None = None  # a checkpoint's loader position, for the next train loader

    def prepare_data(self) -> None:
        if self.spec is not None:
            self.spec.prepare()

    def setup(self, stage: str | None = None) -> None:
        if self.manifest is not None:
            return
        self.manifest, arrays = load_dataset(self.out_dir)
        if self.seed is None:
            self.seed = int(self.manifest["seed"])
        extent = np.asarray(self.manifest["config"]["size"][:2], dtype=float)
        used = arrays["layout_index"][~arrays["skipped"]]
        train_ids, val_ids = split_layouts(used, self.val_fraction, self.seed)
        self.train_layouts, self.val_layouts = train_ids, val_ids
        position = {int(k): i for i, k in enumerate(arrays["layout_index"])}
        maps = map_tensor(arrays["concentration"], arrays["auxiliary"], arrays["occupancy"], self.map_size,
                          self.map_inputs, float(self.manifest["config"]["resolution"]))
        self.arrays, self.extent = arrays, extent

        def subset(ids):
            keep = np.isin(arrays["layout"], ids)
            rows = [position[int(k)] for k in ids]
            return TrajectoryDataset(arrays["paths"][keep], arrays["layout"][keep], maps[rows], ids, extent)

        self.train_set = subset(train_ids)
        self.val_set = subset(val_ids)

    def counts(self) -> dict:
        """Layout and trajectory counts and the data set hash (for checkpoint metadata)."""
        self.setup()
        c = self.manifest["counts"]
        return {"layouts": c["layouts_used"], "trajectories": c["trajectories"],
                "train_layouts": len(self.train_layouts), "val_layouts": len(self.val_layouts),
                "train_trajectories": len(self.train_set), "val_trajectories": len(self.val_set),
                "dataset_hash": self.manifest["dataset_hash"]}

    def train_dataloader(self):
        sampler = layout_batches(self.train_set.slot, self.batch_size, self.group_size, self.augment, True,
                                 self.seed, drop_last=len(self.train_set) > self.batch_size)
        self._train_loader = ResumableLoader(self.train_set, batch_sampler=sampler, collate_fn=self.train_set.collate,
                                             num_workers=self.num_workers)
        self._apply_train_state()
        return self._train_loader

    # The training loader's position also travels as data-module state: Lightning restores the data
    # module before the trainer first builds the training loader (configure_optimizers asks for the
    # number of steps), while a loader's own state is applied only when the loader is built later.
    def state_dict(self) -> dict:
        return {"train_loader": self._train_loader.state_dict()} if self._train_loader is not None else {}

    def load_state_dict(self, state: dict) -> None:
        self._train_state = state.get("train_loader")
        self._apply_train_state()

    def _apply_train_state(self) -> None:
        """Hand a checkpoint's loader position to the training loader, once: a later loader starts
        its epoch from the beginning."""
        if self._train_loader is not None and self._train_state is not None:
            self._train_loader.load_state_dict(self._train_state)
            self._train_state = None

    def val_dataloader(self):
        sampler = layout_batches(self.val_set.slot, self.batch_size, self.group_size, seed=self.seed + 1,
                                 reshuffle=False, shard_block=1)  # a small validation set still reaches every rank
        return DataLoader(self.val_set, batch_sampler=sampler, collate_fn=self.val_set.collate,
                          num_workers=self.num_workers)
