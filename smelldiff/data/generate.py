"""Generate a procedural expert data set: ``python -m smelldiff.data.generate data=procedural_paper``.

Layouts are split into shards; shards are made in parallel worker processes (deterministic:
layout i depends only on (seed, i)), written atomically, and reused on a rerun when their file
and config match (so an interrupted run resumes). The manifest is written last.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing as mp
import time
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path

import hydra
import numpy as np
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from smelldiff.cache import config_key
from smelldiff.config_files import config_entry
from smelldiff.data.expert import ExpertConfig, make_layout
from smelldiff.data.store import (
    DATA_FORMAT,
    DATA_VERSION,
    DatasetFileError,
    content_hash,
    damaged_shards,
    read_manifest,
    read_shard,
    sha256_file,
    write_shard,
)


@dataclass(frozen=True)
class DatasetSpec:
    """One procedural data set (``conf/data/<name>.yaml``): where it lives, how it is generated, and
    which of its layouts are held out. ``expert`` holds the :class:`ExpertConfig` settings;
    ``val_fraction`` of the layouts (a permutation seeded by ``seed``) form the validation split."""

    name: str
    out_dir: str
    n_layouts: int
    seed: int
    shard_size: int
    workers: int
    expert: dict
    val_fraction: float

    def key(self) -> str:
        """The config key a data set made from this spec carries in its manifest."""
        return dataset_key(self.n_layouts, self.seed, self.expert, self.shard_size)

    def generate(self, progress: bool = True) -> dict:
        """Make (or resume) this data set; return the manifest."""
        return generate(self.out_dir, self.n_layouts, self.seed, self.expert, self.shard_size, self.workers,
                        progress)

    def prepare(self, progress: bool = True) -> dict | None:
        """Generate (or complete) the set unless ``out_dir`` already holds one made from this spec
        with every shard intact; a missing or damaged shard is removed and made again (the intact
        ones are kept). The new manifest, or None when the folder was left alone."""
        folder = Path(self.out_dir)
        try:
            manifest = read_manifest(folder)
            if manifest.get("config_key") == self.key():
                damaged = damaged_shards(folder, manifest)
                if not damaged:
                    return None
                warnings.warn(f"data set {folder}: {len(damaged)} shard(s) missing or damaged "
                              f"({', '.join(p.name for p in damaged[:3])}); making them again", stacklevel=2)
                for path in damaged:
                    path.unlink(missing_ok=True)
        except DatasetFileError:
            pass  # missing, unreadable or of another format: make it
        return self.generate(progress)


def dataset_spec(name: str, data_dir: str | Path = "data") -> DatasetSpec:
    """The committed spec ``conf/data/<name>.yaml``, its folder under ``data_dir`` (``paths.data_dir``)."""
    import hydra

    # the entry's ${paths.data_dir} is resolved against ``data_dir``, as in a Hydra run's config
    cfg = OmegaConf.create({"paths": {"data_dir": str(data_dir)}, "data": config_entry("data", name)})
    return hydra.utils.instantiate(cfg.data, _convert_="all")


def _shard_job(args) -> dict:
    folder, shard, lo, hi, seed, cfg_dict, key = args
    cfg = ExpertConfig(**cfg_dict)
    path = Path(folder) / f"shard_{shard:04d}.npz"
    if path.exists():
        try:
            header, arrays = read_shard(path)
            if header.get("config_key") == key and header.get("layouts") == [lo, hi]:
                return {"file": path.name, "layouts": [lo, hi], "sha256": sha256_file(path), "reused": True,
                        "content_sha256": content_hash(arrays), **header["counts"]}
        except ValueError:
            pass  # a broken shard is regenerated
    samples = [make_layout(i, seed, cfg) for i in range(lo, hi)]
    paths = [s.paths for s in samples]
    arrays = {
        "occupancy": np.stack([s.occupancy for s in samples]), "inflated": np.stack([s.inflated for s in samples]),
        "concentration": np.stack([s.concentration for s in samples]),
        "auxiliary": np.stack([s.auxiliary for s in samples]),
        "layout_kind": np.array([s.kind == "cluttered" for s in samples], dtype=np.int8),
        "layout_index": np.arange(lo, hi, dtype=np.int32), "skipped": np.array([s.skipped for s in samples]),
        "dropped": np.array([s.dropped for s in samples], dtype=np.int32),
        "paths": np.concatenate(paths).astype(np.float32),
        "planner": np.concatenate([s.planner for s in samples]).astype(np.int8),
        "layout": np.concatenate([np.full(len(p), i, dtype=np.int32) for i, p in zip(range(lo, hi), paths,
                                                                                        strict=True)]),
    }
    counts = {"trajectories": int(len(arrays["paths"])), "skipped": int(arrays["skipped"].sum()),
              "dropped": int(arrays["dropped"].sum())}
    header = {"format": DATA_FORMAT, "version": DATA_VERSION, "shard": shard, "layouts": [lo, hi],
              "config_key": key, "counts": counts}
    return {"file": path.name, "layouts": [lo, hi], "sha256": write_shard(path, arrays, header), "reused": False,
            "content_sha256": content_hash(arrays), **counts}


def dataset_key(n_layouts: int, seed: int, expert: dict, shard_size: int) -> str:
    """The key a data set made from these generation settings carries in its manifest."""
    cfg = ExpertConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in expert.items()})
    return config_key(asdict(cfg), seed, n_layouts, shard_size, DATA_VERSION)


def generate(out_dir: str | Path, n_layouts: int, seed: int, expert: dict, shard_size: int = 25,
             workers: int = 2, progress: bool = True) -> dict:
    """Make (or resume) the data set in ``out_dir``; return the manifest."""
    cfg = ExpertConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in expert.items()})
    if n_layouts < 1 or shard_size < 1:
        raise ValueError(f"n_layouts and shard_size must be >= 1, got {n_layouts} and {shard_size}")
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    cfg_dict = asdict(cfg)
    key = dataset_key(n_layouts, seed, expert, shard_size)
    jobs = [(str(folder), s, lo, min(lo + shard_size, n_layouts), seed, cfg_dict, key)
            for s, lo in enumerate(range(0, n_layouts, shard_size))]
    t0 = time.perf_counter()
    if workers > 1:
        with mp.get_context("spawn").Pool(workers) as pool:
            results = list(tqdm(pool.imap(_shard_job, jobs), total=len(jobs), desc="shards", disable=not progress))
    else:
        results = [_shard_job(j) for j in tqdm(jobs, desc="shards", disable=not progress)]
    digest = hashlib.sha256("".join(r["content_sha256"] for r in results).encode()).hexdigest()
    manifest = {
        "format": DATA_FORMAT, "version": DATA_VERSION, "seed": seed, "n_layouts": n_layouts,
        "shard_size": shard_size, "config": cfg_dict, "config_key": key, "dataset_hash": digest,
        "counts": {"layouts": n_layouts, "layouts_skipped": sum(r["skipped"] for r in results),
                   "layouts_used": n_layouts - sum(r["skipped"] for r in results),
                   "trajectories": sum(r["trajectories"] for r in results),
                   "dropped_requests": sum(r["dropped"] for r in results)},
        "shards": [{k: r[k] for k in ("file", "layouts", "sha256", "content_sha256", "trajectories", "skipped")}
                   for r in results],
        "generation_s": time.perf_counter() - t0, "reused_shards": sum(r["reused"] for r in results),
    }
    (folder / "manifest.json").write_text(json.dumps(manifest, indent=1))
    return manifest


@hydra.main(version_base="1.3", config_path="../conf", config_name="generate")
def main(cfg: DictConfig) -> dict:
    spec = hydra.utils.instantiate(cfg.data, _convert_="all")
    manifest = spec.generate()
    print(json.dumps({"out_dir": spec.out_dir, **manifest["counts"], "dataset_hash": manifest["dataset_hash"],
                      "generation_s": round(manifest["generation_s"], 2)}))
    return manifest["counts"]


if __name__ == "__main__":
    main()
