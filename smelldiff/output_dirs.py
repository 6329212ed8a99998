"""Output folders: written only if the project made them, by one run at a time.

:func:`replaced_folder` (a command that replaces its folder as a whole, the demo): a run writes
into ``<out>.partial`` (made with ``mkdir``, which fails when it exists, so a second writer is
refused instead of mixing its files with the first's), marks it with :data:`MARKER`, and only
then replaces ``<out>``, which must be missing, empty or marked: a folder the project did not
make is never deleted. A failed run removes its partial folder and leaves ``<out>`` as it was.

:func:`claimed_folder` (a suite, which writes its files into the folder): the folder must be
missing, empty or marked, and a lock file made with ``O_EXCL`` refuses a second writer while the
first runs.
"""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

MARKER = ".smelldiff-output"


class OutputFolderError(ValueError):
    """An output folder that cannot be replaced: not made by the project, or being written now."""


def check_replaceable(out: Path, what: str, ignore: tuple[Path, ...] = ()) -> None:
    """Raise :class:`OutputFolderError` unless ``out`` is missing, an empty folder, or a folder the
    project made (it holds :data:`MARKER`); ``out`` must not hold the working folder either.
    Entries of ``ignore`` (e.g. the run's own Hydra folder made inside ``out``) do not count."""
    out = Path(out)
    here = Path.cwd().resolve()
    if out.exists() and (here == out.resolve() or out.resolve() in here.parents):
        raise OutputFolderError(f"{what} {out} holds the working folder {here}: choose a folder of its own")
    if not out.exists():
        return
    if not out.is_dir():
        raise OutputFolderError(f"{what} {out} exists and is not a folder: choose another path")
    skip = {Path(p).resolve() for p in ignore}
    if any(p.resolve() not in skip for p in out.iterdir()) and not (out / MARKER).is_file():
        raise OutputFolderError(f"{what} {out} exists and was not made by smelldiff (it has no {MARKER}); "
                                "choose another folder, or empty or remove this one")


@contextmanager
def replaced_folder(out: str | Path, what: str, made_by: str) -> Iterator[Path]:
    """Yield the staging folder ``<out>.partial``; on success it replaces ``out`` (see the module
    docstring). ``made_by`` (e.g. ``"smelldiff demo"``) goes into the marker."""
    out = Path(out)
    check_replaceable(out, what)
    partial = out.with_name(out.name + ".partial")
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        partial.mkdir()
    except FileExistsError:
        raise OutputFolderError(f"{what} {out} is being written by another run ({partial} exists); wait for it, "
                                f"or remove {partial} if no run is writing") from None
    try:
        yield partial
        (partial / MARKER).write_text(json.dumps({"made_by": made_by, "pid": os.getpid()}) + "\n")
        check_replaceable(out, what)  # still ours: nothing else appeared there meanwhile
        if out.exists():
            shutil.rmtree(out)
        partial.rename(out)
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise


LOCK = ".smelldiff-lock"


@contextmanager
def claimed_folder(out: str | Path, what: str, made_by: str, ignore: tuple[Path, ...] = ()) -> Iterator[Path]:
    """Yield ``out`` (made if missing, marked) while this run alone writes into it (see the module
    docstring; ``ignore`` as in :func:`check_replaceable`); the lock goes when the run ends,
    however it ends."""
    out = Path(out)
    check_replaceable(out, what, ignore)
    out.mkdir(parents=True, exist_ok=True)
    lock = out / LOCK
    try:
        fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        raise OutputFolderError(f"{what} {out} is being written by another run ({lock} exists); wait for it, or "
                                f"remove {lock} if no run is writing") from None
    try:
        os.write(fd, f"{os.getpid()}\n".encode())
        os.close(fd)
        (out / MARKER).write_text(json.dumps({"made_by": made_by}) + "\n")
        yield out
    finally:
        lock.unlink(missing_ok=True)
