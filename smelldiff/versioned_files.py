"""Versioned files: ``.npz`` arrays plus a JSON header with a format name and version (never
pickled), and JSON documents carrying the same two keys.

Every file type the project writes (fields, flows, sweep maps, data-set shards) goes through here,
so a wrong, old or corrupt file always gets an error that names the file and the problem.
"""

from __future__ import annotations

import json
import math
import zipfile
import zlib
from pathlib import Path

import numpy as np

MAX_NPZ_BYTES = 4 * 2**30  # a project array file larger than this is refused (the largest it writes are MiB)
MAX_JSON_BYTES = 256 * 2**20  # and a JSON document


def is_finite_number(value) -> bool:
    """A finite int or float read from a file (not a bool, a string or a list)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def checked_file(path: str | Path, error: type[Exception], what: str, max_bytes: int) -> Path:
    """``path`` if it is a regular file of at most ``max_bytes``; otherwise ``error`` naming it (a
    folder, a device such as /dev/zero, or a file over the cap)."""
    path = Path(path)
    if not path.exists():
        raise error(f"{what} file {str(path)!r} does not exist")
    if not path.is_file():
        raise error(f"{what} file {str(path)!r} is not a regular file (a folder or a device)")
    size = path.stat().st_size
    if size > max_bytes:
        raise error(f"{path}: {size} bytes, more than the {max_bytes} bytes a {what} file may hold")
    return path


def write_npz(path: str | Path, arrays: dict[str, np.ndarray], header: dict) -> Path:
    """Write ``arrays`` and ``header`` (which must hold "format" and "version") atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp.npz")
    with tmp.open("wb") as fh:
        np.savez_compressed(fh, header=np.array(json.dumps(header)), **arrays)
    tmp.replace(path)
    return path


def read_npz(path: str | Path, fmt: str, version: int, keys: tuple[str, ...], error: type[Exception],
             what: str) -> tuple[dict, dict[str, np.ndarray]]:
    """(header, arrays) of a file written by :func:`write_npz`; ``error`` names any problem."""
    path = checked_file(path, error, what, MAX_NPZ_BYTES)
    if not zipfile.is_zipfile(path):
        raise error(f"{path}: not a readable {what} file (not an .npz archive, as the project writes them)")
    try:
        with np.load(path, allow_pickle=False) as data:
            header = json.loads(str(data["header"]))
            arrays = {k: np.asarray(data[k]) for k in keys}
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, json.JSONDecodeError, EOFError, zlib.error,
            RecursionError) as err:
        raise error(f"{path}: not a readable {what} file ({type(err).__name__}: {err})") from None
    if not isinstance(header, dict):
        raise error(f"{path}: the {what} file's header is not a JSON object (got {type(header).__name__})")
    if header.get("format") != fmt or header.get("version") != version:
        raise error(f"{path}: format {header.get('format')!r} v{header.get('version')} is not {fmt!r} v{version}")
    return header, arrays


def read_json_document(path: str | Path, error: type[Exception], what: str):
    """The parsed JSON of ``path``; ``error`` names a missing file or invalid JSON."""
    path = checked_file(path, error, what, MAX_JSON_BYTES)
    try:
        return json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise error(f"{path}: not valid JSON ({err})") from None
    except RecursionError:
        raise error(f"{path}: JSON nested too deeply to be a {what} file") from None


def read_json(path: str | Path, fmt: str, version: int, error: type[Exception], what: str) -> dict:
    """A JSON document whose "format" and "version" keys must equal ``fmt`` and ``version``."""
    data = read_json_document(path, error, what)
    if not isinstance(data, dict) or data.get("format") != fmt or data.get("version") != version:
        got = (data.get("format"), data.get("version")) if isinstance(data, dict) else (None, None)
        raise error(f"{path}: format {got[0]!r} v{got[1]} is not {fmt!r} v{version}")
    return data
