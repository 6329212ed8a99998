"""On-disk cache of expensive artefacts (flow fields, dispersion fields, datasets).

Entries live under ``$SMELLDIFF_CACHE`` (default ``.cache/smelldiff``) keyed by a hash of the
config that made them; the cache is safe to delete. A corrupt entry is recomputed.
"""

from __future__ import annotations

import hashlib
import json
import os
import warnings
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
        _remove(path)
    obj = compute()
    if hasattr(obj, "meta"):
        obj.meta["cache_key"] = key
    if enabled:
        tmp = path.with_name(f"{path.stem}.tmp{os.getpid()}{suffix}")  # one per process: writers may race
        try:
            obj.save(tmp)
            tmp.replace(path)
        except OSError as err:  # a read-only or full cache: keep what was computed, run uncached
            warnings.warn(f"the cache entry {path} could not be written ({err.strerror or err}); the result is used "
                          "without caching it (set SMELLDIFF_CACHE to a writable folder)", stacklevel=2)
            if tmp.is_file():
                tmp.unlink()
    return obj


def _remove(path: Path) -> None:
    """Remove a damaged entry, a file or anything else found under its name (another process may
    have removed it first); an entry that cannot be removed is left, and recomputed each time."""
    import shutil

    try:
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path)
        else:
            path.unlink(missing_ok=True)
    except OSError as err:
        warnings.warn(f"the damaged cache entry {path} could not be removed ({err.strerror or err})", stacklevel=3)
