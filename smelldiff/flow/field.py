"""FlowField: air velocity on a room grid, with sampling, disc means, save/load and caching."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smelldiff.versioned_files import read_npz, write_npz
from smelldiff.world.grid import Grid
from smelldiff.world.interpolation import sample_linear

FLOW_FORMAT = "smelldiff.flow_field"
FLOW_VERSION = 1


class FlowFileError(ValueError):
    """A flow file that is missing, corrupt, of another format or version, or inconsistent."""


@dataclass
class FlowField:
    """Velocity at cell centres.

    Attributes
    ----------
    velocity
        (ny, nx, 2) [u, v] or (nz, ny, nx, 3) [u, v, w] in m/s.
    grid
        The 2-D or 3-D room grid it lives on.
    fluid
        ``grid.shape`` bool, True where the flow is defined (False inside obstacles).
    meta
        Provenance: backend, inlet speed, room hash, solver residuals, ...
    """

    velocity: np.ndarray
    grid: Grid
    fluid: np.ndarray
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.velocity = np.asarray(self.velocity, dtype=float)
        self.fluid = np.asarray(self.fluid, dtype=bool)
        if self.velocity.shape != self.grid.shape + (self.grid.ndim,):
            raise ValueError(f"velocity shape {self.velocity.shape} does not match grid {self.grid.shape} "
                             f"with {self.grid.ndim} components")
        if self.fluid.shape != self.grid.shape:
            raise ValueError(f"fluid mask shape {self.fluid.shape} does not match grid {self.grid.shape}")

    @property
    def ndim(self) -> int:
        return self.grid.ndim

    def sample(self, points: np.ndarray) -> np.ndarray:
        """Bilinear (2-D) / trilinear (3-D) velocity at world points (..., ndim) -> (..., ndim) m/s."""
        return sample_linear(self.velocity, self.grid, points)

    def speed(self) -> np.ndarray:
        """|velocity| in m/s, ``grid.shape``."""
        return np.linalg.norm(self.velocity, axis=-1)

    def direction(self) -> np.ndarray:
        """Horizontal flow direction atan2(v, u) in rad, ``grid.shape``."""
        return np.arctan2(self.velocity[..., 1], self.velocity[..., 0])

    def disc_mean(self, points: np.ndarray, radius: float = 0.4) -> np.ndarray:
        """Mean velocity of the fluid cells whose centres lie within ``radius`` m of each point.

        In 3-D the disc is horizontal, in the cell layer of each point. ``points`` (..., ndim)
        -> (..., ndim); NaN where no fluid cell is that close. The paper's gate uses 0.4 m.
        """
        points = np.asarray(points, dtype=float)
        flat = points.reshape(-1, self.ndim)
        plane = self.planar_index(flat)
        centres = self.grid.planar().cell_centres()
        out = np.full(flat.shape, np.nan)
        for k, (p, layer) in enumerate(zip(flat, plane, strict=True)):
            near = (np.linalg.norm(centres - p[:2], axis=-1) <= radius + 1e-12) & self._fluid_plane(layer)
            if near.any():
                out[k] = self._velocity_plane(layer)[near].mean(axis=0)
        return out.reshape(points.shape)

    def planar_index(self, points: np.ndarray) -> np.ndarray:
        """Cell layer index of each point (zeros for a 2-D field)."""
        if self.ndim == 2:
            return np.zeros(len(points), dtype=np.int64)
        return np.clip(self.grid.cell_of(points)[:, 0], 0, self.grid.shape[0] - 1)

    def _fluid_plane(self, layer: int) -> np.ndarray:
        return self.fluid if self.ndim == 2 else self.fluid[layer]

    def _velocity_plane(self, layer: int) -> np.ndarray:
        return self.velocity if self.ndim == 2 else self.velocity[layer]

    def extruded(self, grid3d: Grid, fluid3d: np.ndarray) -> FlowField:
        """The horizontal flow repeated in every layer of ``grid3d`` (w = 0), zero in solids."""
        if self.ndim != 2 or grid3d.planar().shape != self.grid.shape:
            raise ValueError("extrusion needs a 2-D field whose grid matches the 3-D grid's plane")
        vel = np.zeros(grid3d.shape + (3,))
        vel[..., :2] = self.velocity[None]
        vel[~fluid3d] = 0.0
        return FlowField(vel, grid3d, fluid3d, {**self.meta, "extruded": True})

    def save(self, path: str | Path) -> Path:
        header = {"format": FLOW_FORMAT, "version": FLOW_VERSION, "resolution": self.grid.resolution,
                  "shape": list(self.grid.shape), "meta": self.meta}
        return write_npz(path, {"velocity": self.velocity, "fluid": self.fluid}, header)


def load_flow(path: str | Path) -> FlowField:
    """Read a flow written by :meth:`FlowField.save`; :class:`FlowFileError` names any problem."""
    header, arrays = read_npz(path, FLOW_FORMAT, FLOW_VERSION, ("velocity", "fluid"), FlowFileError, "flow")
    velocity, fluid = arrays["velocity"], arrays["fluid"]
    grid = Grid(float(header["resolution"]), tuple(header["shape"]))
    if velocity.shape != grid.shape + (grid.ndim,) or fluid.shape != grid.shape:
        raise FlowFileError(f"{path}: arrays {velocity.shape} / {fluid.shape} do not match the header grid "
                            f"{grid.shape}")
    if not np.all(np.isfinite(velocity)):
        raise FlowFileError(f"{path}: velocity contains NaN or inf")
    return FlowField(velocity, grid, fluid, header.get("meta", {}))
