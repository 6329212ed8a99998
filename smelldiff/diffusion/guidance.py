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
  and they stop once no point is in the band (deeper than a micrometre). They do not evaluate
  the network.
- ``smoothing`` lambda: the covariant step of CHOMP (Zucker et al. 2013): each proposal's step of
  its inner waypoints is multiplied by (K^T K + lambda I)^-1, K the first differences of the route
  with its endpoints held, and rescaled so that its largest move (normalised frame) is the raw
  step's. A push on a few waypoints becomes a smooth bend of the stretch around them, so
  neighbouring waypoints are not pushed to opposite sides of an obstacle (which leaves the segment
  between them across it).
- ``recurrence`` k: every guided step that noise follows is done k times (self-recurrence, as in
  Universal Guidance, Bansal et al. 2023, and RePaint's resampling): the guided, noised sample at
  t_prev is taken back to t by q(x_t | x_t_prev) and denoised and guided again, so the model
  re-fits the route to what guidance moved. Each repeat costs one network evaluation.

:class:`Guidance` is the configuration (``conf/guidance/*.yaml``); :meth:`Guidance.for_map` gives
the per-request ``guide(mean, t)`` function the sampler calls. The step runs as one numba kernel
per call, final iterations included.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numba as nb
import numpy as np
import torch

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
    smoothing
        lambda of the covariant (CHOMP) step (None: the raw step, as the paper).
    recurrence
        Times each guided step is done before the next (1: once, as the paper).
    """

    scale: float = PAPER_SCALE
    activation: float = PAPER_ACTIVATION
    segment_points: int = 0
    last_steps: int | None = None
    ramp: bool = False
    final_iterations: int = 0
    smoothing: float | None = None
    recurrence: int = 1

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
        if self.smoothing is not None and not (np.isfinite(self.smoothing) and self.smoothing > 0):
            raise ValueError(f"guidance smoothing must be a finite lambda > 0 or null, got {self.smoothing}")
        if self.recurrence < 1:
            raise ValueError(f"guidance recurrence must be >= 1, got {self.recurrence}")

    def weight(self, t: int, n_steps: int) -> float:
        """The schedule's factor at step t of ``n_steps``."""
        if self.last_steps is not None and t >= self.last_steps:
            return 0.0
        return (n_steps - t) / n_steps if self.ramp else 1.0

    def repeats(self, t: int, n_steps: int) -> int:
        """How often the sampler does step t (``recurrence`` where step t is guided, else 1)."""
        return self.recurrence if self.scale > 0.0 and self.weight(t, n_steps) > 0.0 else 1

    def evaluations(self, steps: list[int], n_steps: int) -> int:
        """Network evaluations of one proposal sampled on ``steps`` (the last step is never repeated)."""
        return sum(self.repeats(t, n_steps) for t in steps[:-1]) + (1 if steps else 0)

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
        # [D, dD/dx, dD/dy] (3, ny, nx) as an image read bilinearly in the normalised frame (x_norm = -1 at
        # the west edge, y_norm = -1 at row 0), clamped at the outer cell centres
        self.fields = np.ascontiguousarray(np.stack([self.clearance, gx, gy]), dtype=np.float32)
        self.to_normalised = torch.tensor(2.0 / self.extent, dtype=torch.float32)
        self._to_normalised = self.to_normalised.numpy().astype(np.float64)  # the kernel's argument
        k = settings.segment_points
        self.s = np.arange(1, k + 1, dtype=np.float64) / (k + 1)  # (k,) positions inside a segment

    def weight(self, t: int) -> float:
        """The schedule's factor at step t."""
        return self.settings.weight(t, self.n_steps)

    def repeats(self, t: int) -> int:
        """How often the sampler does step t (``recurrence`` where step t is guided, else 1)."""
        return self.settings.repeats(t, self.n_steps)

    def smoother(self, horizon: int) -> np.ndarray:
        """(horizon - 2, horizon - 2) (K^T K + lambda I)^-1 of the inner waypoints, (0, 0) when off."""
        return _covariant_matrix(self.settings.smoothing, horizon)

    def __call__(self, mean: torch.Tensor, t: int) -> torch.Tensor:
        w = self.weight(t)
        if self.scale == 0.0 or w == 0.0:
            return mean
        return self._guide(mean, self.scale * w, self.settings.final_iterations if t == 0 else 0)[0]

    def displace(self, mean: torch.Tensor, scale: float) -> tuple[torch.Tensor, bool]:
        """One capped step of every waypoint of ``mean`` (B, H, 2), normalised frame, and whether
        any point was in the band (if none, the result equals ``mean``)."""
        return self._guide(mean, scale, 0)

    def _guide(self, mean: torch.Tensor, scale: float, iterations: int) -> tuple[torch.Tensor, bool]:
        x = np.array(mean.detach().numpy(), dtype=np.float32)  # a copy: the kernel works in place
        active = _guide(x, self.fields, self.s, scale, self.activation, self._to_normalised, iterations,
                        self.smoother(x.shape[1]))
        return torch.from_numpy(x).to(mean.dtype), active


@functools.cache
def _covariant_matrix(lam: float | None, horizon: int) -> np.ndarray:
    """(K^T K + lambda I)^-1 over the horizon - 2 inner waypoints, K the first differences with both
    endpoints held; (0, 0) for lambda None. One per setting, shared by every request (read-only)."""
    if lam is None:
        m = np.zeros((0, 0))
    else:
        n = horizon - 2
        m = np.linalg.inv(2.0 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1) + lam * np.eye(n))
    m = np.ascontiguousarray(m)
    m.flags.writeable = False
    return m


# ---------------------------------------------------------------------------- numba kernels
# At 10 x 32 waypoints a guidance step is a few thousand flops: as tensor operations it costs the
# dispatch of about 25 of them (0.15-0.2 ms), and the final iterations repeat it 32 times.
_kernel = nb.njit(cache=True, error_model="numpy")
IN_BAND = 1e-6  # m: a point counts as in the band when it is deeper than this (a float32 waypoint
# converging onto the band's edge can stay a few nanometres inside it for ever)


@_kernel
def _bilinear3(fields, xn, yn):
    """grid_sample(fields (3, ny, nx), align_corners=False, padding border) at normalised (xn, yn):
    the three values, with one set of weights for all fields."""
    ny, nx = fields.shape[1], fields.shape[2]
    ix = min(max(((xn + 1.0) * nx - 1.0) * 0.5, 0.0), nx - 1.0)
    iy = min(max(((yn + 1.0) * ny - 1.0) * 0.5, 0.0), ny - 1.0)
    x0, y0 = int(ix), int(iy)  # ix, iy >= 0: truncation is the floor
    wx, wy = ix - x0, iy - y0
    x1, y1 = min(x0 + 1, nx - 1), min(y0 + 1, ny - 1)
    w00, w01, w10, w11 = (1 - wy) * (1 - wx), (1 - wy) * wx, wy * (1 - wx), wy * wx
    return (w00 * fields[0, y0, x0] + w01 * fields[0, y0, x1] + w10 * fields[0, y1, x0] + w11 * fields[0, y1, x1],
            w00 * fields[1, y0, x0] + w01 * fields[1, y0, x1] + w10 * fields[1, y1, x0] + w11 * fields[1, y1, x1],
            w00 * fields[2, y0, x0] + w01 * fields[2, y0, x1] + w10 * fields[2, y1, x0] + w11 * fields[2, y1, x1])


@_kernel
def _point_step(fields, xn, yn, scale, activation):
    """The capped step (m, x and y) at the normalised point (xn, yn): min(scale |g|, activation - D)
    along the clearance gradient g, and the point's shortfall max(activation - D, 0)."""
    clearance, gx, gy = _bilinear3(fields, xn, yn)
    norm = max(np.sqrt(gx * gx + gy * gy), 1e-12)
    shortfall = max(activation - clearance, 0.0)
    length = min(scale * norm, shortfall) / norm
    return length * gx, length * gy, shortfall


@_kernel
def _displace(x, fields, s, scale, activation, to_normalised, smooth, step, cap, bent):
    """One capped step of every waypoint of x (B, H, 2) in place, with k = len(s) points inside each
    segment at s (their steps shared by the segment's ends with weights 1 - s and s, each
    waypoint's sum capped at the largest shortfall among its points), made covariant by
    :func:`_bend` when ``smooth`` (H - 2, H - 2) is not empty; whether any point was in the band
    (deeper than :data:`IN_BAND`). ``step`` (H, 2), ``cap`` (H,) and ``bent`` (H, 2) are scratch."""
    b, h, k = x.shape[0], x.shape[1], s.shape[0]
    active = False
    for i in range(b):
        for j in range(h):
            step[j, 0], step[j, 1], cap[j] = _point_step(fields, x[i, j, 0], x[i, j, 1], scale, activation)
            active = active or cap[j] > IN_BAND
        if k > 0:
            for j in range(h - 1):
                seg = 0.0
                for q in range(k):
                    px = (1.0 - s[q]) * x[i, j, 0] + s[q] * x[i, j + 1, 0]
                    py = (1.0 - s[q]) * x[i, j, 1] + s[q] * x[i, j + 1, 1]
                    sx, sy, short = _point_step(fields, px, py, scale, activation)
                    step[j, 0] += (1.0 - s[q]) * sx
                    step[j, 1] += (1.0 - s[q]) * sy
                    step[j + 1, 0] += s[q] * sx
                    step[j + 1, 1] += s[q] * sy
                    seg = max(seg, short)
                active = active or seg > IN_BAND
                cap[j] = max(cap[j], seg)
                cap[j + 1] = max(cap[j + 1], seg)
            for j in range(h):
                norm = max(np.sqrt(step[j, 0] ** 2 + step[j, 1] ** 2), 1e-12)
                factor = min(cap[j] / norm, 1.0)
                step[j, 0] *= factor
                step[j, 1] *= factor
        if smooth.shape[0] > 0:
            _bend(step, smooth, to_normalised, bent)
        for j in range(h):
            x[i, j, 0] += step[j, 0] * to_normalised[0]
            x[i, j, 1] += step[j, 1] * to_normalised[1]
    return active


@_kernel
def _bend(step, smooth, to_normalised, bent):
    """The covariant step in place of ``step`` (H, 2), m: its inner waypoints' steps multiplied by
    ``smooth`` (H - 2, H - 2) and rescaled to the raw step's largest move in the normalised frame;
    the endpoints' steps are 0 (inpainting holds them)."""
    h = step.shape[0]
    raw, big = 0.0, 0.0
    for j in range(1, h - 1):
        bx, by = 0.0, 0.0
        for q in range(h - 2):
            bx += smooth[j - 1, q] * step[q + 1, 0]
            by += smooth[j - 1, q] * step[q + 1, 1]
        bent[j, 0], bent[j, 1] = bx, by
        raw = max(raw, (step[j, 0] * to_normalised[0]) ** 2 + (step[j, 1] * to_normalised[1]) ** 2)
        big = max(big, (bx * to_normalised[0]) ** 2 + (by * to_normalised[1]) ** 2)
    factor = np.sqrt(raw / big) if big > 0.0 else 0.0
    step[0, 0] = step[0, 1] = step[h - 1, 0] = step[h - 1, 1] = 0.0
    for j in range(1, h - 1):
        step[j, 0] = factor * bent[j, 0]
        step[j, 1] = factor * bent[j, 1]


@_kernel
def _guide(x, fields, s, scale, activation, to_normalised, iterations, smooth):
    """:func:`_displace` on x (B, H, 2) in place, then up to ``iterations`` more with the endpoints
    held at x's, stopping once no point is in the band; whether the last step found one in it."""
    h = x.shape[1]
    start, goal = x[:, 0].copy(), x[:, h - 1].copy()
    step, cap, bent = np.empty((h, 2)), np.empty(h), np.empty((h, 2))
    active = _displace(x, fields, s, scale, activation, to_normalised, smooth, step, cap, bent)
    for _ in range(iterations):
        if not active:
            break
        x[:, 0] = start
        x[:, h - 1] = goal
        active = _displace(x, fields, s, scale, activation, to_normalised, smooth, step, cap, bent)
    return active


def warm_up_guidance() -> None:
    """Compile the guidance kernel (or load it from numba's cache) on a one-point request."""
    _guide(np.zeros((1, 2, 2), dtype=np.float32), np.zeros((3, 1, 1), dtype=np.float32), np.zeros(1), 1.0, 1.0,
           np.ones(2), 1, _covariant_matrix(None, 2))  # read-only, as every request's
