"""SmellDiffusion: language-grounded navigation to named gas leaks.

numba caches compiled kernels per source file, but not the helpers a kernel inlines from other
files, so an edit to a helper can leave a stale kernel in the cache. Unless the user chose a
``NUMBA_CACHE_DIR``, the cache lives in a folder keyed by the content of every package module that
uses numba (:data:`NUMBA_MODULES`; a test keeps the list complete): any edit to one of them starts a
fresh cache.
"""

import hashlib
import os
from pathlib import Path

__version__ = "0.1.0"
NUMBA_MODULES = ("diffusion/guidance.py", "dispersion/concentration.py", "dispersion/filaments.py",
                 "planning/astar.py", "planning/jump_point.py", "planning/shortcut.py", "sensing/sensors.py",
                 "world/segments.py")


def _numba_cache_dir() -> Path:
    digest = hashlib.sha256()
    for name in NUMBA_MODULES:
        digest.update(name.encode() + b"\0" + (Path(__file__).parent / name).read_bytes())
    base = Path(os.environ.get("SMELLDIFF_CACHE", ".cache/smelldiff"))
    return (base / "numba" / digest.hexdigest()[:16]).resolve()


os.environ.setdefault("NUMBA_CACHE_DIR", str(_numba_cache_dir()))
