"""Shared pieces of the benchmarks: request sampling, timing, and writing results."""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import numpy as np

from smelldiff.world.occupancy import PlanningMaps

OUT = Path("results/benchmarks")


def free_pairs(maps: PlanningMaps, n: int, min_distance: float = 3.0, seed: int = 0) -> list[tuple]:
    """``n`` start-goal pairs of free cell centres at least ``min_distance`` m apart (paper protocol:
    12 pairs, >= 3 m, NumPy seed 0)."""
    rng = np.random.default_rng(seed)
    free = maps.grid.centre_of(np.argwhere(~maps.inflated))
    pairs = []
    while len(pairs) < n:
        a, b = free[rng.integers(len(free), size=2)]
        if np.linalg.norm(a - b) >= min_distance:
            pairs.append((a, b))
    return pairs


def time_ms(fn) -> float:
    """Wall time of one call of ``fn()`` in ms."""
    t0 = time.perf_counter()
    fn()
    return (time.perf_counter() - t0) * 1e3


def write(name: str, rows: list[dict], markdown: str) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    meta = {"machine": platform.machine(), "processor": platform.processor(), "python": platform.python_version()}
    (OUT / f"{name}.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    (OUT / f"{name}.md").write_text(markdown)
    print(markdown)
    print(f"written: {OUT / name}.json, {OUT / name}.md")
