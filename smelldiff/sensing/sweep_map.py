"""SweepMap: e-nose samples of one gas accumulated on the room's 2-D grid (mean and count per cell)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smelldiff.versioned_files import read_npz, write_npz
from smelldiff.world.grid import Grid

SWEEP_FORMAT = "smelldiff.sweep_map"
SWEEP_VERSION = 1


class SweepFileError(ValueError):
    """A sweep-map file that is missing, corrupt, of another format or inconsistent."""


@dataclass
class SweepMap:
    """mean : (ny, nx) mean reading per cell (0 where unobserved); count : (ny, nx) samples per cell."""

    gas: str
    grid: Grid
    mean: np.ndarray
    count: np.ndarray
    units: str = "ppm"
    meta: dict = field(default_factory=dict)

    @classmethod
    def accumulate(cls, gas: str, grid: Grid, points: np.ndarray, values: np.ndarray, units: str = "ppm",
                   meta: dict | None = None) -> SweepMap:
        """Bin samples at ``points`` (N, >=2) m with ``values`` (N,) into cells."""
        cells = grid.cell_of(np.asarray(points)[:, :2])
        ok = grid.index_in_range(cells)
        flat = np.ravel_multi_index(tuple(cells[ok].T), grid.shape)
        n = int(np.prod(grid.shape))
        count = np.bincount(flat, minlength=n).reshape(grid.shape)
        total = np.bincount(flat, weights=np.asarray(values, dtype=float)[ok], minlength=n).reshape(grid.shape)
        mean = np.divide(total, count, out=np.zeros(grid.shape), where=count > 0)
        return cls(gas, grid, mean, count, units, dict(meta or {}))

    @property
    def observed(self) -> np.ndarray:
        return self.count > 0

    def save(self, path: str | Path) -> Path:
        header = {"format": SWEEP_FORMAT, "version": SWEEP_VERSION, "gas": self.gas, "units": self.units,
                  "resolution": self.grid.resolution, "shape": list(self.grid.shape), "meta": self.meta}
        return write_npz(path, {"mean": self.mean, "count": self.count}, header)


def load_sweep_map(path: str | Path) -> SweepMap:
    header, arrays = read_npz(path, SWEEP_FORMAT, SWEEP_VERSION, ("mean", "count"), SweepFileError, "sweep")
    mean, count = arrays["mean"], arrays["count"]
    grid = Grid(float(header["resolution"]), tuple(header["shape"]))
    if mean.shape != grid.shape or count.shape != grid.shape:
        raise SweepFileError(f"{path}: arrays do not match the header grid {grid.shape}")
    return SweepMap(header["gas"], grid, mean, count, header["units"], header.get("meta", {}))
