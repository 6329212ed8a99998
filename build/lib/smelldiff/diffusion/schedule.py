"""DDPM noise schedule (paper: 64 linearly spaced betas from 1e-4 to 0.02).

Steps are indexed t = 0 .. T-1; alpha_bar_t = prod_{j <= t} (1 - beta_j). The posterior variance
is diffusers' "fixed_small": (1 - alpha_bar_{t-1}) / (1 - alpha_bar_t) beta_t, clamped at 1e-20,
with alpha_bar_{-1} = 1.
"""

from __future__ import annotations

import torch


class DDPMSchedule:
    def __init__(self, n_steps: int = 64, beta_start: float = 1e-4, beta_end: float = 0.02):
        if n_steps < 1 or not 0 < beta_start <= beta_end < 1:
            raise ValueError(f"need n_steps >= 1 and 0 < beta_start <= beta_end < 1, got {n_steps}, "
                             f"{beta_start}, {beta_end}")
        self.n_steps = n_steps
        self.betas = torch.linspace(beta_start, beta_end, n_steps, dtype=torch.float64)
        self.alphas = 1.0 - self.betas
        self.alphas_cumprod = torch.cumprod(self.alphas, dim=0)
        self.alphas_cumprod_prev = torch.cat([torch.ones(1, dtype=torch.float64), self.alphas_cumprod[:-1]])
        self.posterior_variance = (
            (1.0 - self.alphas_cumprod_prev) / (1.0 - self.alphas_cumprod) * self.betas).clamp(min=1e-20)
        self.posterior_mean_coef1 = self.betas * self.alphas_cumprod_prev.sqrt() / (1.0 - self.alphas_cumprod)
        self.posterior_mean_coef2 = (1.0 - self.alphas_cumprod_prev) * self.alphas.sqrt() / (1.0 - self.alphas_cumprod)
        # per-step Python floats for the sampler's hot loop
        self.floats = {name: getattr(self, name).tolist() for name in (
            "alphas_cumprod", "posterior_variance", "posterior_mean_coef1", "posterior_mean_coef2")}

    @staticmethod
    def _at(values: torch.Tensor, t: torch.Tensor, like: torch.Tensor) -> torch.Tensor:
        """values[t] shaped to broadcast against ``like`` (B, ...)."""
        out = values.to(like.device)[t].to(like.dtype)
        return out.reshape(-1, *([1] * (like.ndim - 1)))

    def q_sample(self, x0: torch.Tensor, t: torch.Tensor, noise: torch.Tensor) -> torch.Tensor:
        """x_t = sqrt(alpha_bar_t) x0 + sqrt(1 - alpha_bar_t) noise."""
        ab = self._at(self.alphas_cumprod, t, x0)
        return ab.sqrt() * x0 + (1 - ab).sqrt() * noise

    def predict_x0(self, x_t: torch.Tensor, t: torch.Tensor, eps: torch.Tensor) -> torch.Tensor:
        ab = self._at(self.alphas_cumprod, t, x_t)
        return (x_t - (1 - ab).sqrt() * eps) / ab.sqrt()

    def posterior_mean(self, x0: torch.Tensor, x_t: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        return self._at(self.posterior_mean_coef1, t, x_t) * x0 + self._at(self.posterior_mean_coef2, t, x_t) * x_t

    def variance(self, t: torch.Tensor, like: torch.Tensor) -> torch.Tensor:
        return self._at(self.posterior_variance, t, like)
