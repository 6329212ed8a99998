"""Versioned save/load of scalar fields on a room grid (concentration maps and the like).

A field file is an ``.npz`` with the values, the grid (resolution, shape), the quantity's name
and units, and a format version. Loading validates all of it and names the file on any problem.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smelldiff.versioned_files import is_finite_number, read_npz, write_npz
from smelldiff.world.grid import Grid

FIELD_FORMAT = "smelldiff.grid_field"
FIELD_VERSION = 1


class FieldFileError(ValueError):
    """A field file that is missing, corrupt, of another format or version, or inconsistent."""


@dataclass
class GridField:
    """Values (``grid.shape``) of one quantity on a grid, with units and free-form metadata."""

    values: np.ndarray
    grid: Grid
    quantity: str
    units: str
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.values = np.asarray(self.values, dtype=float)
        if self.values.shape != self.grid.shape:
            raise ValueError(f"field values {self.values.shape} do not match grid shape {self.grid.shape}")

    def normalised(self) -> np.ndarray:
        """Values scaled to [0, 1] by the field maximum (zeros when the field is <= 0 everywhere)."""
        top = float(np.max(self.values)) if self.values.size else 0.0
        if top <= 0:
            return np.zeros_like(self.values)
        return np.clip(self.values / top, 0.0, 1.0)

    def save(self, path: str | Path) -> Path:
        header = {
            "format": FIELD_FORMAT, "version": FIELD_VERSION, "quantity": self.quantity, "units": self.units,
            "resolution": self.grid.resolution, "shape": list(self.grid.shape), "meta": self.meta,
        }
        return write_npz(path, {"values": self.values}, header)


def load_field(path: str | Path) -> GridField:
    """Read a field written by :meth:`GridField.save`; raise :class:`FieldFileError` if it is not one."""
    header, arrays = read_npz(path, FIELD_FORMAT, FIELD_VERSION, ("values",), FieldFileError, "field")
    values = arrays["values"]
    shape = tuple(header.get("shape", ()))
    if values.shape != shape:
        raise FieldFileError(f"{path}: values have shape {values.shape} but the header says {shape}")
    if not np.all(np.isfinite(values)):
        raise FieldFileError(f"{path}: values contain NaN or inf")
    resolution = header.get("resolution")
    if not (is_finite_number(resolution) and resolution > 0):
        raise FieldFileError(f"{path}: header resolution must be a finite number > 0 m, got {resolution!r}")
    missing = [k for k in ("quantity", "units") if not isinstance(header.get(k), str)]
    if missing:
        raise FieldFileError(f"{path}: header lacks {missing} (strings)")
    return GridField(values, Grid(float(resolution), shape), header["quantity"], header["units"],
                     header.get("meta", {}))
