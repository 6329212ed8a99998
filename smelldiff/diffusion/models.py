"""The denoisers eps_theta(X_t, t, h), h = (start, goal, maps M = [C, A, O]) (paper Section
"Trajectory representation and denoising").

V1: the 3 x 60 x 100 map is pooled into one condition vector (strided conv stack + adaptive
average pooling); with start, goal and the step embedding it conditions three residual MLP
blocks over the flattened trajectory.

V3: the map (3 x 64 x 64) is read bilinearly at every noisy waypoint (grid_sample); those local
features, the waypoint itself and the broadcast start/goal feed six residual temporal-conv
blocks conditioned on the step embedding.

V4 (ours): a convolutional map encoder, run once per request, turns the map (with a clearance
channel) into a feature map whose receptive field spans the room; every denoising step reads those
features bilinearly at each noisy waypoint, so the temporal network sees local obstacle context
(where the nearest wall is and which side is open), not three point values. Inputs are also goal-
and start-relative (g - x, x - s), and a pooled map vector joins the step embedding.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import torch
import torch.nn.functional as F
from einops import rearrange, repeat
from torch import nn

from smelldiff.diffusion.blocks import ResidualDilatedBlock, ResidualMLPBlock, ResidualTemporalBlock, time_mlp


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

    def condition(self, start, goal, maps, steps: Sequence[int] | None = None,
                  map_index: torch.Tensor | None = None) -> dict:
        """What does not change over the denoising steps: the pooled map vector and, for the step
        indices ``steps`` a sampler visits, every block's projected condition embedding (``table``,
        see :func:`step_table`). ``map_index`` (B,) names each request's row of ``maps`` (None: one
        map per request)."""
        pooled = self.map_encoder(maps)
        cond = {"map": pooled if map_index is None else pooled[map_index], "start": start, "goal": goal}
        if steps is not None:
            b, n = start.shape[0], len(steps)
            t = repeat(torch.tensor(list(steps), device=start.device), "t -> (t b)", b=b)
            table = self.embedding(t, *(repeat(v, "b c -> (t b) c", t=n) for v in cond.values()))
            cond["table"] = step_table(steps, [rearrange(block.emb(table), "(t b) c -> t b c", b=b)
                                               for block in self.blocks])
        return cond

    STEP_INPUTS = ()

    def step(self, x, projected: list, cond: dict):
        """Sampling: eps for x (B, H, 2) given each block's projected step embedding (B, width)."""
        h = self.inp(rearrange(x, "b h d -> b (h d)"))
        for block, p in zip(self.blocks, projected, strict=True):
            h = block(h, None, p)
        return rearrange(self.out(h), "b (h d) -> b h d", d=2)

    def denoise(self, x, t, cond):
        if "table" in cond:  # sampling: one step index for the whole batch, block embeddings precomputed
            return self.step(x, cond["table"][int(t[0])], cond)
        h = self.inp(rearrange(x, "b h d -> b (h d)"))
        e = self.embedding(t, cond["map"], cond["start"], cond["goal"])
        for block in self.blocks:
            h = block(h, e)
        return rearrange(self.out(h), "b (h d) -> b h d", d=2)

    def forward(self, x, t, start, goal, maps, map_index=None):
        """``map_index`` (B,): row of ``maps`` for each request (None: one map per request)."""
        return self.denoise(x, t, self.condition(start, goal, maps, map_index=map_index))


class TemporalDenoiser(nn.Module):
    """What V3 and V4 share: per-waypoint inputs (``_inputs``) through residual temporal blocks
    conditioned on a step embedding (``_embedding``), and the sampling step over precomputed tables."""

    def step(self, x, projected: list, cond: dict):
        """Sampling: eps for x (B, H, 2) given each block's projected step embedding (B, C)."""
        h = self._inputs(x, cond)
        for block, p in zip(self.blocks, projected, strict=True):
            h = block(h, None, p)
        return rearrange(self.out(h), "b d h -> b h d")

    def denoise(self, x, t, cond):
        if "table" in cond:  # sampling: one step index for the whole batch, block embeddings precomputed
            return self.step(x, cond["table"][int(t[0])], cond)
        h = self._inputs(x, cond)
        e = self._embedding(t, cond)
        for block in self.blocks:
            h = block(h, e)
        return rearrange(self.out(h), "b d h -> b h d")

    def forward(self, x, t, start, goal, maps, map_index=None):
        """``map_index`` (B,): row of ``maps`` for each request (None: one map per request)."""
        return self.denoise(x, t, self.condition(start, goal, maps, map_index=map_index))


class V3(TemporalDenoiser):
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

    def condition(self, start, goal, maps, steps: Sequence[int] | None = None,
                  map_index: torch.Tensor | None = None) -> dict:
        """Maps, endpoints, their embedding and (for the step indices ``steps``) every block's
        projected step embedding (``table``, see :func:`step_table`)."""
        maps = maps if map_index is None or len(maps) == 1 else maps[map_index]  # read_at shares one map
        ends = torch.cat([start, goal], dim=-1)
        cond = {"maps": maps, "ends": repeat(ends, "b c -> b c h", h=self.horizon), "ends_emb": self.goal(ends)}
        if steps is not None:
            e = self.time(torch.tensor(list(steps), device=start.device))[:, None, :] + cond["ends_emb"][None]
            cond["table"] = step_table(steps, [block.emb(e) for block in self.blocks])  # e: (S, B, E)
        return cond

    STEP_INPUTS = ("maps", "ends")

    def _inputs(self, x, cond):
        return self.inp(torch.cat([read_at(cond["maps"], x), rearrange(x, "b h d -> b d h"), cond["ends"]],
                                  dim=1))

    def _embedding(self, t, cond):
        return self.time(t) + cond["ends_emb"]


def step_table(steps: Sequence[int], projected: list[torch.Tensor]) -> dict[int, list[torch.Tensor]]:
    """Step index t -> every block's projected embedding at t, a list of (B, C) tensors, from one
    (S, B, C) tensor per block over the S step indices ``steps``."""
    return {int(t): [p[i] for p in projected] for i, t in enumerate(steps)}


def read_at(features: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
    """Bilinear values of ``features`` (B, C, h, w), or (1, C, h, w) shared by every request, at
    waypoints x (B, H, 2) in [-1, 1]^2 -> (B, C, H)."""
    # grid_sample reads (x, y) with y = -1 at row 0, which is our y = 0 edge: no flip needed
    grid = x.reshape(features.shape[0], -1, x.shape[1], 2)  # (B, 1, H, 2), or (1, B, H, 2) for one map
    out = F.grid_sample(features, grid, mode="bilinear", padding_mode="border", align_corners=False)
    return out.transpose(1, 2).reshape(x.shape[0], -1, x.shape[1])


class MapEncoder(nn.Module):
    """(B, K, H, W) map -> (B, F, H/2, W/2) features. Coordinate channels are appended (CoordConv),
    a 3x3 convolution runs at full resolution, a stride-2 one halves it, and residual blocks of
    dilations ``dilations`` follow (receptive field 4 (1 + sum(dilations)) + 3 input cells)."""

    def __init__(self, in_channels: int, features: int = 32, dilations: tuple = (1, 2, 4, 8), groups: int = 8):
        super().__init__()
        self.stem = nn.Sequential(nn.Conv2d(in_channels + 2, features, 3, padding=1), nn.Mish(),
                                  nn.Conv2d(features, features, 3, stride=2, padding=1),
                                  nn.GroupNorm(groups, features), nn.Mish())
        self.blocks = nn.Sequential(*[ResidualDilatedBlock(features, d, groups) for d in dilations])

    def forward(self, maps: torch.Tensor) -> torch.Tensor:
        b, _, h, w = maps.shape
        ys = torch.linspace(-1.0, 1.0, h, dtype=maps.dtype, device=maps.device)
        xs = torch.linspace(-1.0, 1.0, w, dtype=maps.dtype, device=maps.device)
        coords = torch.stack(torch.meshgrid(xs, ys, indexing="xy"))  # (2, h, w): x, y
        return self.blocks(self.stem(torch.cat([maps, coords.expand(b, -1, -1, -1)], dim=1)))


class V4(TemporalDenoiser):
    """Local-context temporal-conv denoiser. Input x (B, H, 2), t (B,), start/goal (B, 2), maps
    (L, K, h, w) with ``map_index`` (B,) naming each request's map (several requests of a training
    batch share a layout, so the encoder runs once per layout; with L = 1 the one encoded map is
    read by every request without copies); without ``map_index``, L = B."""

    def __init__(self, horizon: int = 32, in_channels: int = 4, features: int = 32, dilations: tuple = (1, 2, 4, 8),
                 channels: int = 64, time_dim: int = 64, emb_dim: int = 128, n_blocks: int = 4, kernel: int = 5):
        super().__init__()
        self.horizon = horizon
        self.encoder = MapEncoder(in_channels, features, tuple(dilations))
        self.time = time_mlp(time_dim, emb_dim)
        self.context = nn.Linear(2 * features + 4, emb_dim)  # pooled features (mean, max), start, goal
        self.inp = nn.Conv1d(features + in_channels + 6, channels, 1)  # features, raw map, x, g - x, x - s
        self.blocks = nn.ModuleList([ResidualTemporalBlock(channels, channels, emb_dim, kernel)
                                     for _ in range(n_blocks)])
        self.out = nn.Conv1d(channels, 2, 1)

    def condition(self, start, goal, maps, steps: Sequence[int] | None = None,
                  map_index: torch.Tensor | None = None, encode: Callable | None = None) -> dict:
        """Encoded maps (per request), endpoints, the context embedding and (for the step indices
        ``steps``) every block's projected step embedding (``table``, see :func:`step_table`).
        ``encode``: what runs ``self.encoder`` (a sampling backend's converted copy of it; None: the
        module itself)."""
        feats = (encode or self.encoder)(maps)
        pooled = torch.cat([feats.mean(dim=(-2, -1)), feats.amax(dim=(-2, -1))], dim=-1)
        if map_index is not None and len(maps) == 1:  # one map for every request: read_at shares it
            pooled = pooled.expand(len(map_index), -1)
        elif map_index is not None:
            feats, pooled, maps = feats[map_index], pooled[map_index], maps[map_index]
        ctx = self.context(torch.cat([pooled, start, goal], dim=-1))
        cond = {"features": feats, "maps": maps, "start": start[:, :, None], "goal": goal[:, :, None], "ctx": ctx}
        if steps is not None:
            e = self.time(torch.tensor(list(steps), device=start.device))[:, None, :] + ctx[None]  # (S, B, E)
            cond["table"] = step_table(steps, [block.emb(e) for block in self.blocks])
        return cond

    STEP_INPUTS = ("features", "maps", "start", "goal")

    def _inputs(self, x, cond):
        xc = rearrange(x, "b h d -> b d h")
        return self.inp(torch.cat([read_at(cond["features"], x), read_at(cond["maps"], x), xc, cond["goal"] - xc,
                                   xc - cond["start"]], dim=1))

    def _embedding(self, t, cond):
        return self.time(t) + cond["ctx"]


MODELS = {"v1": V1, "v3": V3, "v4": V4}
