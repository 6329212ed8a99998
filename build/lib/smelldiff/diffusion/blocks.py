"""Small building blocks shared by the denoisers (diffuser's style: a few lines each)."""

from __future__ import annotations

import math

import torch
from torch import nn


class SinusoidalEmbedding(nn.Module):
    """Step index t (B,) -> (B, dim) sinusoidal features (Transformer / DDPM style)."""

    def __init__(self, dim: int):
        super().__init__()
        self.dim = dim

    def forward(self, t: torch.Tensor) -> torch.Tensor:
        half = self.dim // 2
        freq = torch.exp(-math.log(10000.0) * torch.arange(half, device=t.device, dtype=torch.float32) / (half - 1))
        angle = t.float()[:, None] * freq[None]
        return torch.cat([angle.sin(), angle.cos()], dim=-1)


def time_mlp(dim: int, out: int) -> nn.Sequential:
    """Sinusoidal -> Linear(4 dim) -> Mish -> Linear(out), as in diffuser."""
    return nn.Sequential(SinusoidalEmbedding(dim), nn.Linear(dim, 4 * dim), nn.Mish(), nn.Linear(4 * dim, out))


class ResidualMLPBlock(nn.Module):
    """x + MLP(LayerNorm(x) + embedding): (B, width) with a (B, emb) condition."""

    def __init__(self, width: int, emb: int):
        super().__init__()
        self.norm = nn.LayerNorm(width)
        self.emb = nn.Linear(emb, width)
        self.mlp = nn.Sequential(nn.Linear(width, width), nn.Mish(), nn.Linear(width, width))

    def forward(self, x: torch.Tensor, e: torch.Tensor, projected: torch.Tensor | None = None) -> torch.Tensor:
        """``projected`` = ``self.emb(e)`` when the caller has it precomputed (sampling)."""
        return x + self.mlp(self.norm(x) + (self.emb(e) if projected is None else projected))


class ResidualTemporalBlock(nn.Module):
    """(B, C_in, H) -> (B, C_out, H): Conv1d(k) -> GroupNorm -> Mish, + embedding, again, + 1x1 skip."""

    def __init__(self, c_in: int, c_out: int, emb: int, kernel: int = 5, groups: int = 8):
        super().__init__()
        pad = kernel // 2
        self.block1 = nn.Sequential(nn.Conv1d(c_in, c_out, kernel, padding=pad), nn.GroupNorm(groups, c_out), nn.Mish())
        self.block2 = nn.Sequential(nn.Conv1d(c_out, c_out, kernel, padding=pad), nn.GroupNorm(groups, c_out),
                                    nn.Mish())
        self.emb = nn.Sequential(nn.Mish(), nn.Linear(emb, c_out))
        self.skip = nn.Conv1d(c_in, c_out, 1) if c_in != c_out else nn.Identity()

    def forward(self, x: torch.Tensor, e: torch.Tensor, projected: torch.Tensor | None = None) -> torch.Tensor:
        """``projected`` = ``self.emb(e)`` when the caller has it precomputed (sampling)."""
        h = self.block1(x) + (self.emb(e) if projected is None else projected)[:, :, None]
        return self.block2(h) + self.skip(x)


class ResidualDilatedBlock(nn.Module):
    """(B, C, H, W) -> (B, C, H, W): two 3x3 convolutions of dilation ``dilation``, each GroupNorm ->
    Mish, plus the input. Stacked with growing dilations the receptive field grows geometrically."""

    def __init__(self, channels: int, dilation: int, groups: int = 8):
        super().__init__()
        self.body = nn.Sequential(
            nn.Conv2d(channels, channels, 3, padding=dilation, dilation=dilation), nn.GroupNorm(groups, channels),
            nn.Mish(),
            nn.Conv2d(channels, channels, 3, padding=dilation, dilation=dilation), nn.GroupNorm(groups, channels),
            nn.Mish())

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x + self.body(x)
