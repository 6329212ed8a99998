"""On-disk cache of expensive artefacts (flow fields, dispersion fields, datasets).

Entries live under ``$SMELLDIFF_CACHE`` (default ``.cache/smelldiff``) keyed by a hash of the
config that made them; the cache is safe to delete. A corrupt entry is recomputed.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")


def cache_dir() -> Path:
    return Path(os.environ.get("SMELLDIFF_CACHE", ".cache/smelldiff"))


def config_key(*parts) -> str:
    """Stable 24-hex-digit hash of JSON-serialisable parts (room dicts, configs, versions)."""
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()[:24]


def cached(kind: str, key: str, compute: Callable[[], T], load: Callable[[Path], T],
           enabled: bool = True, suffix: str = ".npz") -> T:
    """Return the entry ``<cache>/<kind>/<key><suffix>`` via ``load``, or ``compute()`` it and save
    it with its ``save(path)`` method. ``load`` must raise ValueError on a corrupt file. The key is
    stored in the entry's ``meta`` and compared on load: an entry of another setting copied under
    this name is removed and recomputed, as is a damaged one. Processes may share the cache: each
    writes its own temporary file and renames it into place."""
    path = cache_dir() / kind / f"{key}{suffix}"
    if enabled and path.exists():
        try:
            obj = load(path)
            if getattr(obj, "meta", {}).get("cache_key") == key:
                return obj
        except (ValueError, FileNotFoundError):
            pass
        path.unlink(missing_ok=True)  # another process may have removed it first
    obj = compute()
    if hasattr(obj, "meta"):
        obj.meta["cache_key"] = key
    if enabled:
        tmp = path.with_name(f"{path.stem}.tmp{os.getpid()}{suffix}")  # one per process: writers may race
        obj.save(tmp)
        tmp.replace(path)
    return obj
