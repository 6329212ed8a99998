"""Shared set-up: under pytest-xdist (``make test`` runs one worker per core) each worker, and every
process it starts, gets its share of the cores for torch's thread pool, so that the workers do not
oversubscribe them (two workers of two threads each on two cores run small tensor ops many times
slower)."""

import os
import sys

_workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
if _workers > 1:
    _share = max(1, (os.cpu_count() or 1) // _workers)
    for _name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_name, str(_share))
    if "torch" in sys.modules:  # imported by a plugin before this file: its pool is already sized
        sys.modules["torch"].set_num_threads(_share)
