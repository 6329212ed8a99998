"""One reverse-diffusion loop with pluggable steps (diffuser's pattern).

``sample_loop`` draws x_T ~ N(0, I), applies the conditioning (endpoint inpainting: the first and
last waypoints are overwritten with s and g before each step and after the final step), and for
each step calls the model, then ``step_fn`` (DDPM ancestral or DDIM) for the denoised mean and
the noise scale, then the optional ``guide_fn`` (after the denoising update, before the noise is
added, as in the paper), then adds the scheduled noise. Steps are plain functions. A guide with
``repeats(t)`` > 1 has step t done that many times, the sample taken back to t by the forward
process between them (self-recurrence; never at the last step, which no noise follows). The
last step is guided as step 0 whatever its index (a distilled student's last step jumps from
t > 0 to x0), so a guide's final iterations run after it.
"""

from __future__ import annotations

from collections.abc import Callable

import torch

from smelldiff.diffusion.schedule import DDPMSchedule


def inpaint(x: torch.Tensor, start: torch.Tensor, goal: torch.Tensor) -> torch.Tensor:
    """Overwrite waypoint 0 with ``start`` and the last waypoint with ``goal`` (B, 2) each."""
    x = x.clone()
    x[:, 0] = start
    x[:, -1] = goal
    return x


def ddpm_coefficients(schedule: DDPMSchedule, t: int, t_prev: int) -> tuple[float, float, float, float, float]:
    """Ancestral step t -> t_prev as (sqrt(a), sqrt(1 - a), p, q, std) with a = alpha_bar_t: x0 =
    (x - sqrt(1 - a) eps) / sqrt(a), mean = p x0 + q x, and the "fixed_small" std (0 at t_prev < 0).
    A strided step (t_prev < t - 1) uses the posterior q(x_t_prev | x_t, x0) of that jump: with
    a' = alpha_bar_t_prev and b = 1 - a / a', p = sqrt(a') b / (1 - a), q = sqrt(a / a') (1 - a') / (1 - a)
    and variance (1 - a') / (1 - a) b; for t_prev = t - 1 these are the schedule's tables."""
    f = schedule.floats
    a = f["alphas_cumprod"][t]
    if t_prev == t - 1:
        std = f["posterior_variance"][t] ** 0.5 if t > 0 else 0.0
        return a**0.5, (1.0 - a) ** 0.5, f["posterior_mean_coef1"][t], f["posterior_mean_coef2"][t], std
    if not -1 <= t_prev < t:
        raise ValueError(f"a DDPM step goes from t to an earlier t_prev >= -1, got {t} -> {t_prev}")
    a_prev = f["alphas_cumprod"][t_prev] if t_prev >= 0 else 1.0
    b = 1.0 - a / a_prev
    std = max((1.0 - a_prev) / (1.0 - a) * b, 1e-20) ** 0.5 if t_prev >= 0 else 0.0
    return (a**0.5, (1.0 - a) ** 0.5, a_prev**0.5 * b / (1.0 - a), (a / a_prev) ** 0.5 * (1.0 - a_prev) / (1.0 - a),
            std)


def ddim_coefficients(schedule: DDPMSchedule, t: int, t_prev: int,
                      eta: float = 0.0) -> tuple[float, float, float, float, float]:
    """DDIM step t -> t_prev (t_prev = -1 ends at x0) in the same form as :func:`ddpm_coefficients`:
    mean = sqrt(a') x0 + sqrt(1 - a' - s^2) eps', with eps' = (x - sqrt(a) x0) / sqrt(1 - a) the
    noise implied by the (clipped) x0, is p x0 + q x."""
    a = schedule.floats["alphas_cumprod"][t]
    a_prev = schedule.floats["alphas_cumprod"][t_prev] if t_prev >= 0 else 1.0
    sigma = eta * ((1 - a_prev) / (1 - a)) ** 0.5 * (1 - a / a_prev) ** 0.5
    direction = max(1 - a_prev - sigma**2, 0.0) ** 0.5
    return a**0.5, (1 - a) ** 0.5, a_prev**0.5 - direction * (a / (1 - a)) ** 0.5, direction / (1 - a) ** 0.5, \
        float(sigma)


def apply_step(coefficients: tuple, x: torch.Tensor, eps: torch.Tensor,
               clip: bool = True) -> tuple[torch.Tensor, float]:
    """(mean, std) of one step from its coefficients, with the x0 estimate clipped to [-1, 1]."""
    sqrt_a, sqrt_1m_a, p, q, std = coefficients
    x0 = (x - sqrt_1m_a * eps) / sqrt_a
    if clip:
        x0 = x0.clamp(-1.0, 1.0)
    return p * x0 + q * x, std


def ddpm_step(schedule: DDPMSchedule, x: torch.Tensor, eps: torch.Tensor, t: int, t_prev: int,
              clip: bool = True) -> tuple[torch.Tensor, float]:
    """Ancestral step t -> t - 1: posterior mean from the (clipped) x0 estimate, fixed_small std."""
    return apply_step(ddpm_coefficients(schedule, t, t_prev), x, eps, clip)


def ddim_step(schedule: DDPMSchedule, x: torch.Tensor, eps: torch.Tensor, t: int, t_prev: int,
              eta: float = 0.0, clip: bool = True) -> tuple[torch.Tensor, float]:
    """DDIM step t -> t_prev (t_prev = -1 ends at x0)."""
    return apply_step(ddim_coefficients(schedule, t, t_prev, eta), x, eps, clip)


def timesteps(n_steps: int, ddim_steps: int | None = None) -> list[int]:
    """Descending step indices: all of them, or ``ddim_steps`` evenly spaced ending at 0."""
    if ddim_steps is None or ddim_steps >= n_steps:
        return list(range(n_steps - 1, -1, -1))
    if ddim_steps < 1:
        raise ValueError(f"ddim_steps must be >= 1, got {ddim_steps}")
    return sorted({int(round(v)) for v in torch.linspace(0, n_steps - 1, ddim_steps).tolist()}, reverse=True)


@torch.inference_mode()
def sample_loop(model, schedule: DDPMSchedule, start: torch.Tensor, goal: torch.Tensor,
                maps: torch.Tensor, horizon: int, generator: torch.Generator, steps: list[int] | None = None,
                step_fn: Callable = ddpm_step, guide_fn: Callable | None = None,
                conditioning: Callable = inpaint, map_index: torch.Tensor | None = None) -> torch.Tensor:
    """Reverse diffusion for a batch of requests; returns x_0 (B, horizon, 2) in the normalised frame.

    ``model`` is a denoiser with ``condition(start, goal, maps, steps)`` (computed once) and
    ``denoise(x, t, cond)`` predicting the noise; ``guide_fn(mean, t)`` returns a displaced mean
    (normalised frame), and its optional ``repeats(t)`` how often step t is done;
    ``step_fn(schedule, x, eps, t, t_prev)`` returns (mean, std). ``map_index``
    (B,) names each request's row of ``maps`` (several samples of one request share its map).
    """
    steps = list(range(schedule.n_steps - 1, -1, -1)) if steps is None else steps
    b = start.shape[0]
    cond = model.condition(start, goal, maps, steps=steps, map_index=map_index)
    t_batch = {t: torch.full((b,), t, dtype=torch.long, device=start.device) for t in steps}
    x = torch.randn((b, horizon, 2), generator=generator, dtype=start.dtype, device=start.device)
    x = conditioning(x, start, goal)
    repeats = getattr(guide_fn, "repeats", None)
    for i, t in enumerate(steps):
        t_prev = steps[i + 1] if i + 1 < len(steps) else -1
        n = repeats(t) if repeats is not None and t_prev >= 0 else 1
        if n > 1:
            a = schedule.floats["alphas_cumprod"][t] / schedule.floats["alphas_cumprod"][t_prev]
        for r in range(n):
            if r > 0:  # self-recurrence: x_t_prev back to t by q(x_t | x_t_prev)
                noise = torch.randn(x.shape, generator=generator, dtype=x.dtype, device=x.device)
                x = conditioning(a**0.5 * x + (1.0 - a) ** 0.5 * noise, start, goal)
            eps = model.denoise(x, t_batch[t], cond)
            mean, std = step_fn(schedule, x, eps, t, t_prev)
            if guide_fn is not None:  # the last step, which no noise follows, is guided as step 0
                mean = guide_fn(mean, t if t_prev >= 0 else 0)
            if isinstance(std, float) and std == 0.0:
                x = conditioning(mean, start, goal)
            else:
                noise = torch.randn(mean.shape, generator=generator, dtype=mean.dtype, device=mean.device)
                x = conditioning(mean + std * noise, start, goal)
    return x
