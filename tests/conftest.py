"""Shared set-up: under pytest-xdist (``make test`` runs one worker per core) each worker, and every
process it starts, gets its share of the cores for torch's thread pool, so that the workers do not
oversubscribe them (two workers of two threads each on two cores run small tensor ops many times
slower). It runs before any test module imports torch."""

import os

_workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
if _workers > 1:
    for _name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_name, str(max(1, (os.cpu_count() or 1) // _workers)))
