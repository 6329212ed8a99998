"""On-disk layout of a procedural data set: shards of layouts plus a manifest.

Each shard (``shard_XXXX.npz``, no pickles) holds the maps of its layouts once and the
trajectories that reference them by global layout index. The manifest (``manifest.json``) holds
the format version, the generating config and seed, per-shard file and content SHA-256 hashes and
counts, and the data set hash (SHA-256 over the shard content hashes in order: bit-identical for
the same config and seed).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from smelldiff.versioned_files import read_json, read_npz, write_npz

DATA_FORMAT = "smelldiff.procedural_dataset"
DATA_VERSION = 1
SHARD_KEYS = ("occupancy", "inflated", "concentration", "auxiliary", "layout_kind", "layout_index", "skipped",
              "dropped", "paths", "planner", "layout")


class DatasetFileError(ValueError):
    """A data set folder, manifest or shard that is missing, corrupt or inconsistent."""


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with Path(path).open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def content_hash(arrays: dict[str, np.ndarray]) -> str:
    """SHA-256 over the arrays' dtypes, shapes and bytes in ``SHARD_KEYS`` order (independent of the
    zip container, whose timestamps change from run to run)."""
    h = hashlib.sha256()
    for k in SHARD_KEYS:
        a = np.ascontiguousarray(arrays[k])
        h.update(f"{k}:{a.dtype.str}:{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def write_shard(path: Path, arrays: dict[str, np.ndarray], header: dict) -> str:
    """Write atomically; return the file's SHA-256 (integrity check on load)."""
    return sha256_file(write_npz(path, arrays, header))


def read_shard(path: Path) -> tuple[dict, dict[str, np.ndarray]]:
    return read_npz(path, DATA_FORMAT, DATA_VERSION, SHARD_KEYS, DatasetFileError, "data set shard")


def read_manifest(folder: Path) -> dict:
    if not (Path(folder) / "manifest.json").exists():
        raise DatasetFileError(f"no data set at {folder} (manifest.json missing): generate it with "
                               "`python -m smelldiff.data.generate data=<name>`")
    return read_json(Path(folder) / "manifest.json", DATA_FORMAT, DATA_VERSION, DatasetFileError, "manifest")


def damaged_shards(folder: str | Path, manifest: dict) -> list[Path]:
    """The shards the manifest lists that are missing or whose SHA-256 differs from it."""
    folder = Path(folder)
    return [folder / s["file"] for s in manifest["shards"]
            if not (folder / s["file"]).is_file() or sha256_file(folder / s["file"]) != s["sha256"]]


def load_dataset(folder: str | Path, verify: bool = True) -> tuple[dict, dict[str, np.ndarray]]:
    """Manifest and all shards concatenated (maps per layout, trajectories with global layout index)."""
    folder = Path(folder)
    manifest = read_manifest(folder)
    parts = []
    for shard in manifest["shards"]:
        path = folder / shard["file"]
        if not path.exists():
            raise DatasetFileError(f"{path}: shard listed in the manifest is missing")
        if verify and sha256_file(path) != shard["sha256"]:
            raise DatasetFileError(f"{path}: SHA-256 does not match the manifest (corrupt or changed shard)")
        parts.append(read_shard(path)[1])
    arrays = {k: np.concatenate([p[k] for p in parts]) for k in SHARD_KEYS}
    return manifest, arrays
