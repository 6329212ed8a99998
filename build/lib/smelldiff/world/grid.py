"""Regular grids over a room: the one place that owns world <-> index arithmetic.

Arrays are indexed ``[iy, ix]`` (2-D) or ``[iz, iy, ix]`` (3-D). Cell ``(iy, ix)`` spans
``[ix r, (ix + 1) r] x [iy r, (iy + 1) r]`` and has centre ``((ix + 0.5) r, (iy + 0.5) r)``.
Points are always given in world order ``[x, y(, z)]`` (m).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_AXES = "xyz"


@dataclass(frozen=True)
class Grid:
    """A regular grid with its origin at the room's lower-left floor corner.

    Parameters
    ----------
    resolution
        Cell edge length in m.
    shape
        ``(ny, nx)`` or ``(nz, ny, nx)`` cell counts (array order).
    """

    resolution: float
    shape: tuple[int, ...]

    def __post_init__(self) -> None:
        if self.resolution <= 0:
            raise ValueError(f"grid resolution must be > 0 m, got {self.resolution}")
        if len(self.shape) not in (2, 3) or min(self.shape) < 1:
            raise ValueError(f"grid shape must be (ny, nx) or (nz, ny, nx) of positive ints, got {self.shape}")
        object.__setattr__(self, "shape", tuple(int(n) for n in self.shape))

    @classmethod
    def for_extent(cls, extent: tuple[float, ...], resolution: float) -> Grid:
        """Grid covering ``extent = (x, y[, z])`` m exactly; the resolution must divide it."""
        counts = []
        for axis, length in zip(_AXES, extent, strict=False):
            n = length / resolution
            if n < 1 or abs(n - round(n)) > 1e-6:
                raise ValueError(
                    f"resolution {resolution} m does not divide the {axis} extent {length} m"
                )
            counts.append(int(round(n)))
        return cls(resolution, tuple(reversed(counts)))

    @property
    def ndim(self) -> int:
        return len(self.shape)

    @property
    def counts_xyz(self) -> tuple[int, ...]:
        """Cell counts in world order ``(nx, ny[, nz])``."""
        return tuple(reversed(self.shape))

    @property
    def extent(self) -> np.ndarray:
        """Physical size ``[x, y(, z)]`` in m, shape (ndim,)."""
        return np.asarray(self.counts_xyz, dtype=float) * self.resolution

    def axis_centres(self, axis: str) -> np.ndarray:
        """Cell-centre coordinates in m along ``axis`` ('x', 'y' or 'z'), shape (n_axis,)."""
        n = self.counts_xyz[_AXES.index(axis)]
        return (np.arange(n) + 0.5) * self.resolution

    def cell_centres(self) -> np.ndarray:
        """Centres of every cell in world order, shape ``shape + (ndim,)`` in m."""
        axes = [self.axis_centres(a) for a in _AXES[: self.ndim]]
        mesh = np.meshgrid(*reversed(axes), indexing="ij")  # array order
        return np.stack(list(reversed(mesh)), axis=-1)

    def continuous_index(self, points: np.ndarray) -> np.ndarray:
        """Fractional array indices of world points, where cell centres are integers.

        ``points`` (..., ndim) in m -> (..., ndim) in array order ``[iy, ix]`` / ``[iz, iy, ix]``.
        """
        points = np.asarray(points, dtype=float)
        return (points[..., ::-1] / self.resolution) - 0.5

    def cell_of(self, points: np.ndarray) -> np.ndarray:
        """Index of the cell containing each point, (..., ndim) int in array order.

        Points on a shared face go to the upper cell; the room's far boundary maps into the
        last cell. Out-of-grid points give out-of-range indices (check with :meth:`inside`).
        """
        points = np.asarray(points, dtype=float)
        idx = np.floor(points[..., ::-1] / self.resolution).astype(np.int64)
        upper = np.asarray(self.shape)
        on_far_face = np.isclose(points[..., ::-1], upper * self.resolution, rtol=0, atol=1e-12)
        return np.where(on_far_face, upper - 1, idx)

    def centre_of(self, indices: np.ndarray) -> np.ndarray:
        """World centre (m) of cells given in array order, (..., ndim) -> (..., ndim)."""
        indices = np.asarray(indices, dtype=float)
        return (indices[..., ::-1] + 0.5) * self.resolution

    def inside(self, points: np.ndarray) -> np.ndarray:
        """Whether each point (..., ndim) lies in the closed grid extent."""
        points = np.asarray(points, dtype=float)
        return np.all((points >= 0.0) & (points <= self.extent), axis=-1)

    def index_in_range(self, indices: np.ndarray) -> np.ndarray:
        """Whether integer indices (..., ndim, array order) address a cell of this grid."""
        indices = np.asarray(indices)
        return np.all((indices >= 0) & (indices < np.asarray(self.shape)), axis=-1)

    def planar(self) -> Grid:
        """The 2-D ``(ny, nx)`` grid under a 3-D grid (itself if already 2-D)."""
        return self if self.ndim == 2 else Grid(self.resolution, self.shape[1:])
