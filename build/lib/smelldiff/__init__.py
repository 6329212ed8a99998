"""SmellDiffusion: language-grounded navigation to named gas leaks.

numba caches compiled kernels per source file, but not the helpers a kernel inlines from other
files, so an edit to a helper can leave a stale kernel in the cache. Unless the user chose a
``NUMBA_CACHE_DIR``, the cache lives in a folder keyed by the content of every package module that
uses numba: any edit to one of them starts a fresh cache.
"""

import hashlib
import os
from pathlib import Path

__version__ = "0.1.0"


def _numba_cache_dir() -> Path:
    digest = hashlib.sha256()
    for path in sorted(Path(__file__).parent.rglob("*.py")):
        text = path.read_bytes()
        if b"\nimport numba" in text or b"\nfrom numba" in text:
            digest.update(path.relative_to(Path(__file__).parent).as_posix().encode() + b"\0" + text)
    base = Path(os.environ.get("SMELLDIFF_CACHE", ".cache/smelldiff"))
    return (base / "numba" / digest.hexdigest()[:16]).resolve()


os.environ.setdefault("NUMBA_CACHE_DIR", str(_numba_cache_dir()))
