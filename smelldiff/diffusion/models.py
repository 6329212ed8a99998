"""The denoisers eps_theta(X_t, t, h), h = (start, goal, maps M = [C, A, O]) (paper Section
"Trajectory representation and denoising").

V1: the 3 x 60 x 100 map is pooled into one condition vector (strided conv stack + adaptive
average pooling); with start, goal and the step embedding it conditions three residual MLP
blocks over the flattened trajectory.

V3: the map (3 x 64 x 64) is read bilinearly at every noisy waypoint (grid_sample); those local
features, the waypoint itself and the broadcast start/goal feed six residual temporal-conv
blocks conditioned on the step embedding.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from einops import rearrange, repeat
from torch import nn

from smelldiff.diffusion.blocks import ResidualMLPBlock, ResidualTemporalBlock, time_mlp


class V1(nn.Module):
    """MLP denoiser. Input x (B, H, 2), t (B,), start/goal (B, 2), maps (B, 3, 60, 100)."""

    def __init__(self, horizon: int = 32, width: int = 256, map_channels: tuple = (16, 32, 64), pool: tuple = (3, 5),
                 cond_dim: int = 128, time_dim: int = 64, n_blocks: int = 3):
        super().__init__()
        self.horizon = horizon
        layers, c_in = [], 3
        for c in map_channels:
            layers += [nn.Conv2d(c_in, c, 3, stride=2, padding=1), nn.Mish()]
            c_in = c
        self.map_encoder = nn.Sequential(*layers, nn.AdaptiveAvgPool2d(pool), nn.Flatten(),
                                         nn.Linear(c_in * pool[0] * pool[1], cond_dim))
        self.time = time_mlp(time_dim, cond_dim)
        self.cond = nn.Sequential(nn.Linear(2 * cond_dim + 4, cond_dim), nn.Mish(), nn.Linear(cond_dim, cond_dim))
        self.inp = nn.Linear(horizon * 2, width)
        self.blocks = nn.ModuleList([ResidualMLPBlock(width, cond_dim) for _ in range(n_blocks)])
        self.out = nn.Sequential(nn.LayerNorm(width), nn.Linear(width, horizon * 2))

    def embedding(self, t, map_vec, start, goal):
        return self.cond(torch.cat([map_vec, self.time(t), start, goal], dim=-1))

    def condition(self, start, goal, maps, n_steps: int | None = None) -> dict:
        """What does not change over the denoising steps: the pooled map vector and, when
        ``n_steps`` is given, the condition embedding of every step (T, B, cond_dim)."""
        cond = {"map": self.map_encoder(maps), "start": start, "goal": goal}
        if n_steps:
            b = start.shape[0]
            t = repeat(torch.arange(n_steps, device=start.device), "t -> (t b)", b=b)
            table = self.embedding(t, *(repeat(v, "b c -> (t b) c", t=n_steps) for v in cond.values()))
            cond["table"] = [rearrange(block.emb(table), "(t b) c -> t b c", b=b) for block in self.blocks]
        return cond

    def denoise(self, x, t, cond):
        h = self.inp(rearrange(x, "b h d -> b (h d)"))
        if "table" in cond:  # sampling: one step index for the whole batch, block embeddings precomputed
            k = int(t[0])
            for block, table in zip(self.blocks, cond["table"], strict=True):
                h = block(h, None, table[k])
        else:
            e = self.embedding(t, cond["map"], cond["start"], cond["goal"])
            for block in self.blocks:
                h = block(h, e)
        return rearrange(self.out(h), "b (h d) -> b h d", d=2)

    def forward(self, x, t, start, goal, maps):
        return self.denoise(x, t, self.condition(start, goal, maps))


class V3(nn.Module):
    """Map-reading temporal-conv denoiser. Input x (B, H, 2), t (B,), start/goal (B, 2), maps (B, 3, 64, 64)."""

    def __init__(self, horizon: int = 32, channels: int = 16, time_dim: int = 64, emb_dim: int = 128,
                 n_blocks: int = 6, kernel: int = 5):
        super().__init__()
        self.horizon = horizon
        self.time = time_mlp(time_dim, emb_dim)
        self.goal = nn.Linear(4, emb_dim)
        self.inp = nn.Conv1d(3 + 2 + 4, channels, 1)  # local map features, waypoint, start and goal
        self.blocks = nn.ModuleList([ResidualTemporalBlock(channels, channels, emb_dim, kernel)
                                     for _ in range(n_blocks)])
        self.out = nn.Conv1d(channels, 2, 1)

    @staticmethod
    def read_maps(maps: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
        """Bilinear map values at waypoints x (B, H, 2) in [-1, 1]^2 -> (B, 3, H)."""
        # grid_sample reads (x, y) with y = -1 at row 0, which is our y = 0 edge: no flip needed
        grid = rearrange(x, "b h d -> b 1 h d")
        feats = F.grid_sample(maps, grid, mode="bilinear", padding_mode="border", align_corners=False)
        return rearrange(feats, "b c 1 h -> b c h")

    def condition(self, start, goal, maps, n_steps: int | None = None) -> dict:
        """Maps, endpoints, their embedding and (with ``n_steps``) every step's time embedding."""
        ends = torch.cat([start, goal], dim=-1)
        cond = {"maps": maps, "ends": repeat(ends, "b c -> b c h", h=self.horizon), "ends_emb": self.goal(ends)}
        if n_steps:
            e = self.time(torch.arange(n_steps, device=start.device))[:, None, :] + cond["ends_emb"][None]  # (T, B, E)
            cond["table"] = [block.emb(e) for block in self.blocks]
        return cond

    def denoise(self, x, t, cond):
        feats = torch.cat([self.read_maps(cond["maps"], x), rearrange(x, "b h d -> b d h"), cond["ends"]], dim=1)
        h = self.inp(feats)
        if "table" in cond:  # sampling: one step index for the whole batch, block embeddings precomputed
            k = int(t[0])
            for block, table in zip(self.blocks, cond["table"], strict=True):
                h = block(h, None, table[k])
        else:
            e = self.time(t) + cond["ends_emb"]
            for block in self.blocks:
                h = block(h, e)
        return rearrange(self.out(h), "b d h -> b h d")

    def forward(self, x, t, start, goal, maps):
        return self.denoise(x, t, self.condition(start, goal, maps))


MODELS = {"v1": V1, "v3": V3}
