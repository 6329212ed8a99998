"""Clearance guidance (paper): after each denoising update, waypoints whose obstacle distance D is
below ``activation`` m are displaced by ``scale`` times the finite-difference clearance gradient
(computed per grid cell, so a scale is calibrated for a map resolution), converted from world
metres back to the normalised frame; the scheduled noise is added afterwards by the sampler.

One refinement of ours: a displacement never exceeds what brings D up to ``activation`` (the
step is min(scale |g|, activation - D) along g), so a waypoint is not thrown past the activation
band and back at every step.

Options beyond the paper, all off in its configuration (``conf/guidance/paper.yaml``):

- ``segment_points`` k > 0: segment-aware guidance. The paper's step sees only waypoints, so a
  segment cutting a corner between two clear waypoints is never pushed. Here k points are also
  placed inside every segment (at s = j / (k + 1)); each point's capped step (as above) is shared
  by the segment's two waypoints with the interpolation weights (1 - s, s) (the chain rule of a
  cost on interpolated points, as in Motion Planning Diffusion's collision costs), summed per
  waypoint, and the sum capped at the largest shortfall among its points.
- a schedule over the denoising steps: ``last_steps`` k guides only the last k steps (t < k), and
  ``ramp`` scales the step by (T - t) / T, weak while the sample is still mostly noise.
- ``final_iterations`` m: m more capped steps after the last denoising step (t = 0), where no
  noise follows, each read at the points the last one moved (as Motion Planning Diffusion repeats
  its guide steps), so near-misses converge out of the band; the endpoints are held between them,
  and they stop once no point is in the band. They do not evaluate the network.

:class:`Guidance` is the configuration (``conf/guidance/*.yaml``); :meth:`Guidance.for_map` gives
the per-request ``guide(mean, t)`` function the sampler calls.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F

from smelldiff.world.grid import Grid

PAPER_ACTIVATION = 0.9  # m
PAPER_SCALE = 5.0


@dataclass(frozen=True)
class Guidance:
    """Clearance guidance settings.

    Parameters
    ----------
    scale
        Guidance scale (paper: 5); 0 switches guidance off.
    activation
        Distance in m below which a point is pushed (paper: 0.9 m).
    segment_points
        Points placed inside each segment (0: the paper's waypoint guidance).
    last_steps
        Guide only the last ``last_steps`` denoising steps (None: every step, as the paper).
    ramp
        Weight each step's guidance by (T - t) / T over the T diffusion steps.
    final_iterations
        Extra capped steps after the last denoising step (paper: 0).
    """

    scale: float = PAPER_SCALE
    activation: float = PAPER_ACTIVATION
    segment_points: int = 0
    last_steps: int | None = None
    ramp: bool = False
    final_iterations: int = 0

    def __post_init__(self):
        if not np.isfinite(self.scale) or self.scale < 0:
            raise ValueError(f"guidance scale must be a finite number >= 0, got {self.scale}")
        if not np.isfinite(self.activation) or self.activation <= 0:
            raise ValueError(f"guidance activation must be a finite distance > 0 m, got {self.activation}")
        if self.segment_points < 0:
            raise ValueError(f"guidance segment_points must be >= 0, got {self.segment_points}")
        if self.last_steps is not None and self.last_steps < 1:
            raise ValueError(f"guidance last_steps must be >= 1 or null, got {self.last_steps}")
        if self.final_iterations < 0:
            raise ValueError(f"guidance final_iterations must be >= 0, got {self.final_iterations}")

    @property
    def paper_form(self) -> bool:
        """True when these settings are the paper's form (waypoints only, every step)."""
        return (self.segment_points == 0 and self.last_steps is None and not self.ramp
                and self.final_iterations == 0)

    def for_map(self, clearance: np.ndarray, grid: Grid, n_steps: int) -> ClearanceGuidance | None:
        """The guide function for one map (None when the scale is 0)."""
        return None if self.scale == 0.0 else ClearanceGuidance(clearance, grid, self, n_steps)


class ClearanceGuidance:
    """``guide(mean, t)`` for :func:`smelldiff.diffusion.sampling.sample_loop`.

    Parameters
    ----------
    clearance
        (ny, nx) distance in m to the nearest original occupied cell (0 on occupied cells).
    grid
        The 2-D grid of ``clearance``.
    settings
        A :class:`Guidance`.
    n_steps
        Diffusion steps T of the model (for ``ramp``).
    """

    def __init__(self, clearance: np.ndarray, grid: Grid, settings: Guidance = Guidance(), n_steps: int = 64):
        self.clearance = np.asarray(clearance, dtype=float)
        self.grid = grid
        self.settings = settings
        self.scale = float(settings.scale)
        self.activation = float(settings.activation)
        self.n_steps = int(n_steps)
        gy, gx = np.gradient(self.clearance)  # per grid cell (m per cell)
        self.extent = grid.extent
        # [D, dD/dx, dD/dy] as an image read with bilinear sampling in the normalised frame (x_norm = -1 at
        # the west edge, y_norm = -1 at row 0), clamped at the outer cell centres
        self.fields = torch.tensor(np.stack([self.clearance, gx, gy])[None], dtype=torch.float32)
        self.to_normalised = torch.tensor(2.0 / self.extent, dtype=torch.float32)
        k = settings.segment_points
        self.s = torch.arange(1, k + 1, dtype=torch.float32) / (k + 1)  # (k,) positions inside a segment
        self._interpolation: dict[int, torch.Tensor] = {}

    def weight(self, t: int) -> float:
        """The schedule's factor at step t."""
        s = self.settings
        if s.last_steps is not None and t >= s.last_steps:
            return 0.0
        return (self.n_steps - t) / self.n_steps if s.ramp else 1.0

    def point_steps(self, points: torch.Tensor, scale: float) -> tuple[torch.Tensor, torch.Tensor]:
        """Capped steps (..., 2) in m at ``points`` (..., 2) (normalised frame), and each point's
        shortfall activation - D (..., 1), 0 where D >= activation."""
        shape = points.shape[:-1]
        grid = points.reshape(1, 1, -1, 2).to(torch.float32)
        d, gx, gy = F.grid_sample(self.fields, grid, mode="bilinear", padding_mode="border",
                                  align_corners=False)[0, :, 0]  # (N,) each; gradient in m per cell
        norm = torch.hypot(gx, gy).clamp(min=1e-12)
        shortfall = (self.activation - d).clamp(min=0.0)
        length = torch.minimum(scale * norm, shortfall) / norm
        return torch.stack([length * gx, length * gy], dim=-1).reshape(*shape, 2), shortfall.reshape(*shape, 1)

    def __call__(self, mean: torch.Tensor, t: int) -> torch.Tensor:
        w = self.weight(t)
        if self.scale == 0.0 or w == 0.0:
            return mean
        x, active = self.displace(mean, self.scale * w)
        for _ in range(self.settings.final_iterations if t == 0 else 0):
            if not active:  # every point is out of the band: the remaining steps are all zero
                break
            x[:, 0], x[:, -1] = mean[:, 0], mean[:, -1]
            x, active = self.displace(x, self.scale * w)
        return x

    def interpolation(self, h: int) -> torch.Tensor:
        """(h + (h - 1) k, h) weights that give the h waypoints and then, segment by segment, the k
        points inside each segment from the waypoints (its transpose sums point steps per waypoint)."""
        if h not in self._interpolation:
            k = len(self.s)
            inner = torch.zeros(h - 1, k, h)
            rows = torch.arange(h - 1)
            inner[rows, :, rows] = 1 - self.s
            inner[rows, :, rows + 1] = self.s
            self._interpolation[h] = torch.cat([torch.eye(h), inner.reshape(-1, h)])
        return self._interpolation[h]

    def displace(self, mean: torch.Tensor, scale: float) -> tuple[torch.Tensor, bool]:
        """One capped step of every waypoint of ``mean`` (B, H, 2), normalised frame, and whether
        any point was in the band (if none, the result equals ``mean``)."""
        b, h, _ = mean.shape
        weights = self.interpolation(h)  # (N, H)
        steps, shortfalls = self.point_steps(weights @ mean, scale)  # (B, N, 2), (B, N, 1)
        if not bool(shortfalls.any()):
            return mean, False
        if not len(self.s):
            return mean + (steps * self.to_normalised).to(mean.dtype), True
        step = weights.T @ steps  # (B, H, 2): each waypoint's own step plus its share of its segments' points
        cap = shortfalls[:, :h]
        seg_cap = shortfalls[:, h:].reshape(b, h - 1, -1).amax(dim=2, keepdim=True)  # (B, H - 1, 1)
        cap = torch.maximum(cap, torch.maximum(F.pad(seg_cap, (0, 0, 0, 1)), F.pad(seg_cap, (0, 0, 1, 0))))
        norm = torch.hypot(step[..., 0], step[..., 1]).unsqueeze(-1)
        step = step * torch.clamp(cap / norm.clamp(min=1e-12), max=1.0)
        return mean + (step * self.to_normalised).to(mean.dtype), True
