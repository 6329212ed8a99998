"""LightningDataModule over a procedural data set, split by layout.

Each item: ``x0`` (32, 2) normalised waypoints, ``start`` and ``goal`` (2,), and ``maps`` (3, H, W)
= [C, A, O] at the model's resolution: C and A through the diffusion input adapter
log(1 + c) / max log(1 + c) per layout, O the uninflated occupancy. Optional augmentation
reflects layout and path in x and/or y (valid: the grid is symmetric under those flips).
"""

from __future__ import annotations

from pathlib import Path

import lightning as L
import numpy as np
import torch
import torch.nn.functional as F
from torch.utils.data import DataLoader, Dataset

from smelldiff.data.frame import to_normalised
from smelldiff.data.store import load_dataset


def adapt_concentration(c: np.ndarray) -> np.ndarray:
    """The diffusion input adapter: log(1 + c) renormalised to [0, 1] (zeros stay zeros)."""
    c = np.log1p(np.maximum(np.asarray(c, dtype=np.float64), 0.0))
    top = c.max(axis=(-2, -1), keepdims=True)
    return np.divide(c, top, out=np.zeros_like(c), where=top > 0).astype(np.float32)


def map_tensor(concentration, auxiliary, occupancy, size: tuple[int, int] | None) -> torch.Tensor:
    """[C, A, O] as (L, 3, H, W) float32 (bilinear resampling to ``size`` when given)."""
    maps = np.stack([adapt_concentration(concentration), adapt_concentration(auxiliary),
                     np.asarray(occupancy, dtype=np.float32)], axis=-3)
    t = torch.from_numpy(np.ascontiguousarray(maps))
    squeeze = t.ndim == 3
    if squeeze:
        t = t[None]
    if size is not None and tuple(t.shape[-2:]) != tuple(size):
        t = F.interpolate(t, size=tuple(size), mode="bilinear", align_corners=False)
    return t[0] if squeeze else t


class TrajectoryDataset(Dataset):
    def __init__(self, paths: np.ndarray, layout: np.ndarray, maps: torch.Tensor, layout_ids: np.ndarray,
                 extent: np.ndarray, augment: bool, seed: int):
        self.x0 = torch.from_numpy(to_normalised(paths, extent).astype(np.float32))
        slot = {int(k): i for i, k in enumerate(layout_ids)}
        self.slot = torch.tensor([slot[int(k)] for k in layout], dtype=torch.long)
        self.layout = torch.from_numpy(layout.astype(np.int64))
        self.maps = maps
        self.augment = augment
        self.generator = torch.Generator().manual_seed(seed)

    def __len__(self) -> int:
        return len(self.x0)

    def __getitem__(self, i: int) -> dict:
        x0 = self.x0[i].clone()
        maps = self.maps[self.slot[i]]
        if self.augment:
            flip = torch.randint(0, 2, (2,), generator=self.generator)
            if flip[0]:
                x0[:, 0] = -x0[:, 0]
                maps = maps.flip(-1)
            if flip[1]:
                x0[:, 1] = -x0[:, 1]
                maps = maps.flip(-2)
        return {"x0": x0, "start": x0[0].clone(), "goal": x0[-1].clone(), "maps": maps, "layout": self.layout[i]}


def split_layouts(layout_ids: np.ndarray, val_fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Disjoint train / val layout ids (a seeded permutation; at least one of each)."""
    ids = np.array(sorted(set(int(i) for i in layout_ids)))
    perm = np.random.default_rng(seed).permutation(ids)
    n_val = min(max(1, int(round(val_fraction * len(ids)))), len(ids) - 1)
    return np.sort(perm[n_val:]), np.sort(perm[:n_val])


class ProceduralDataModule(L.LightningDataModule):
    """Parameters mirror ``conf/data/*.yaml``; ``map_size`` is (H, W) of the model's map input
    (v1: (60, 100), v3: (64, 64)). When ``out_dir`` holds no data set yet, ``prepare_data`` generates
    it from the generation keys of the same config (``n_layouts``, ``expert``, ...)."""

    def __init__(self, out_dir: str, map_size=(60, 100), val_fraction: float = 0.1, batch_size: int = 256,
                 augment: bool = True, num_workers: int = 0, seed: int = 0, n_layouts: int | None = None,
                 expert: dict | None = None, shard_size: int = 25, workers: int = 2, name: str = ""):
        super().__init__()
        self.out_dir = Path(out_dir)
        self.map_size = tuple(map_size)
        self.val_fraction = val_fraction
        self.batch_size = batch_size
        self.augment = augment
        self.num_workers = num_workers
        self.seed = seed
        self.generation = {"n_layouts": n_layouts, "seed": seed, "expert": expert or {}, "shard_size": shard_size,
                           "workers": workers}
        self.manifest = None

    def prepare_data(self) -> None:
        if (self.out_dir / "manifest.json").exists() or self.generation["n_layouts"] is None:
            return
        from smelldiff.data.generate import generate

        generate(self.out_dir, **self.generation)

    def setup(self, stage: str | None = None) -> None:
        if self.manifest is not None:
            return
        self.manifest, arrays = load_dataset(self.out_dir)
        extent = np.asarray(self.manifest["config"]["size"][:2], dtype=float)
        used = arrays["layout_index"][~arrays["skipped"]]
        train_ids, val_ids = split_layouts(used, self.val_fraction, self.seed)
        self.train_layouts, self.val_layouts = train_ids, val_ids
        position = {int(k): i for i, k in enumerate(arrays["layout_index"])}
        maps = map_tensor(arrays["concentration"], arrays["auxiliary"], arrays["occupancy"], self.map_size)
        self.arrays, self.extent = arrays, extent

        def subset(ids, augment, seed):
            keep = np.isin(arrays["layout"], ids)
            rows = [position[int(k)] for k in ids]
            return TrajectoryDataset(arrays["paths"][keep], arrays["layout"][keep], maps[rows], ids, extent,
                                     augment, seed)

        self.train_set = subset(train_ids, self.augment, self.seed)
        self.val_set = subset(val_ids, False, self.seed + 1)

    def counts(self) -> dict:
        """Layout and trajectory counts and the data set hash (for checkpoint metadata)."""
        self.setup()
        c = self.manifest["counts"]
        return {"layouts": c["layouts_used"], "trajectories": c["trajectories"],
                "train_layouts": len(self.train_layouts), "val_layouts": len(self.val_layouts),
                "train_trajectories": len(self.train_set), "val_trajectories": len(self.val_set),
                "dataset_hash": self.manifest["dataset_hash"]}

    def train_dataloader(self):
        return DataLoader(self.train_set, batch_size=self.batch_size, shuffle=True, num_workers=self.num_workers,
                          generator=torch.Generator().manual_seed(self.seed), drop_last=len(self.train_set) >
                          self.batch_size)

    def val_dataloader(self):
        return DataLoader(self.val_set, batch_size=self.batch_size, shuffle=False, num_workers=self.num_workers)
