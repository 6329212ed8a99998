"""Shared set-up: under pytest-xdist (``make test`` runs one worker per core) each worker, and every
process it starts, gets its share of the cores for torch's thread pool, so that the workers do not
oversubscribe them (two workers of two threads each on two cores run small tensor ops many times
slower). It runs before any test module imports torch."""

import os

_workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
if _workers > 1:
    for _name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_name, str(max(1, (os.cpu_count() or 1) // _workers)))


import pytest  # noqa: E402  (after the thread settings above, which must precede any torch import)

BOX_WORLD = """name: box_world
size: [4.0, 3.0, 1.2]
resolution: 0.1
obstacles:
  - {min: [1.8, 1.2, 0.0], max: [2.2, 1.8, 1.0]}
inlets:
  - {wall: west, span: [0.5, 2.5], z: [0.0, 1.2]}
outlets:
  - {wall: east, span: [0.5, 2.5], z: [0.0, 1.2]}
robot_radius: 0.2
spawn: [0.4, 0.4, 0.0]
"""


@pytest.fixture(scope="session")
def box_world(tmp_path_factory) -> str:
    """Path of a 4 m x 3 m x 1.2 m world with one box, a west inlet and an east outlet: small enough
    for a mission or a source-term model in seconds."""
    path = tmp_path_factory.mktemp("worlds") / "box_world.yaml"
    path.write_text(BOX_WORLD)
    return str(path)
