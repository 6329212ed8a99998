"""Clearance guidance (paper): after each denoising update, waypoints whose obstacle distance D is
below ``activation`` m are displaced by ``scale`` times the finite-difference clearance gradient
(computed per grid cell, so a scale is calibrated for a map resolution), converted from world
metres back to the normalised frame; the scheduled noise is added afterwards by the sampler.

One refinement of ours: a displacement never exceeds what brings D up to ``activation`` (the
step is min(scale |g|, activation - D) along g), so a waypoint is not thrown past the activation
band and back at every step."""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F

from smelldiff.world.grid import Grid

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
        self.extent = grid.extent
        # [D, dD/dx, dD/dy] as an image read with bilinear sampling in the normalised frame (x_norm = -1 at
        # the west edge, y_norm = -1 at row 0), clamped at the outer cell centres
        self.fields = torch.tensor(np.stack([self.clearance, gx, gy])[None], dtype=torch.float32)
        self.to_normalised = torch.tensor(2.0 / self.extent, dtype=torch.float32)

    def __call__(self, mean: torch.Tensor, t: int) -> torch.Tensor:
        if self.scale == 0.0:
            return mean
        grid = mean[None].to(torch.float32)  # (1, B, H, 2)
        vals = F.grid_sample(self.fields, grid, mode="bilinear", padding_mode="border", align_corners=False)[0]
        gradient = torch.stack([vals[1], vals[2]], dim=-1)  # (B, H, 2) m per cell
        norm = gradient.norm(dim=-1, keepdim=True).clamp(min=1e-12)
        shortfall = (self.activation - vals[0]).clamp(min=0.0)[..., None]  # 0 where D >= activation
        step_world = torch.minimum(self.scale * norm, shortfall) * gradient / norm
        return mean + (step_world * self.to_normalised).to(mean.dtype)
