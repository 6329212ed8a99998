"""Clearance guidance (paper): after each denoising update, waypoints whose obstacle distance is
below ``activation`` m are displaced by ``scale`` times the finite-difference clearance gradient
(computed per grid cell, so a scale is calibrated for a map resolution), converted from world
metres back to the normalised frame; the scheduled noise is added afterwards by the sampler."""

from __future__ import annotations

import numpy as np
import torch

from smelldiff.world.grid import Grid
from smelldiff.world.interpolation import sample_linear

PAPER_ACTIVATION = 0.9  # m
PAPER_SCALE = 5.0


class ClearanceGuidance:
    """``guide(mean, t)`` for :func:`smelldiff.diffusion.sampling.sample_loop`.

    Parameters
    ----------
    clearance
        (ny, nx) distance in m to the nearest original occupied cell.
    grid
        The 2-D grid of ``clearance``.
    scale
        Guidance scale (paper: 5); 0 returns the mean unchanged.
    activation
        Distance in m below which a waypoint is pushed (paper: 0.9 m).
    """

    def __init__(self, clearance: np.ndarray, grid: Grid, scale: float = PAPER_SCALE,
                 activation: float = PAPER_ACTIVATION):
        self.clearance = np.asarray(clearance, dtype=float)
        self.grid = grid
        self.scale = float(scale)
        self.activation = float(activation)
        gy, gx = np.gradient(self.clearance)  # per grid cell (m per cell)
        self.gradient = np.stack([gx, gy], axis=-1)
        self.extent = grid.extent

    def __call__(self, mean: torch.Tensor, t: int) -> torch.Tensor:
        if self.scale == 0.0:
            return mean
        uv = mean.detach().cpu().numpy().astype(float)
        xy = (uv + 1.0) * 0.5 * self.extent
        active = sample_linear(self.clearance, self.grid, xy) < self.activation
        step = self.scale * sample_linear(self.gradient, self.grid, xy) * active[..., None]
        return mean + torch.from_numpy(2.0 * step / self.extent).to(mean.dtype)
