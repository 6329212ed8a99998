"""The denoisers' map input: named rasters stacked into one (L, K, H, W) tensor.

Channels, by name (``MAP_INPUTS``):

- ``concentration`` and ``auxiliary``: log(1 + c) renormalised to [0, 1] per layout;
- ``occupancy``: the uninflated occupancy (walls included), 0 / 1;
- ``clearance``: distance to the nearest occupied cell, clipped at ``CLEARANCE_CLIP`` m and divided
  by it (0 on obstacles, 1 in open space), the obstacle distance a denoiser needs to keep away from
  walls without first inferring it from occupancy.

The paper's v1 and v3 read [concentration, auxiliary, occupancy] (``PAPER_INPUTS``).
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F

from smelldiff.world.occupancy import clearance_map

MAP_INPUTS = ("concentration", "auxiliary", "occupancy", "clearance")
PAPER_INPUTS = ("concentration", "auxiliary", "occupancy")
CLEARANCE_CLIP = 1.0  # m


def adapt_concentration(c: np.ndarray) -> np.ndarray:
    """The diffusion input adapter: log(1 + c) renormalised to [0, 1] (zeros stay zeros)."""
    c = np.log1p(np.maximum(np.asarray(c, dtype=np.float64), 0.0))
    top = c.max(axis=(-2, -1), keepdims=True)
    return np.divide(c, top, out=np.zeros_like(c), where=top > 0).astype(np.float32)


def clearance_channel(occupancy: np.ndarray, resolution: float) -> np.ndarray:
    """min(D, clip) / clip for occupancy (..., ny, nx) on cells of ``resolution`` m."""
    occ = np.asarray(occupancy, dtype=bool)
    flat = occ.reshape(-1, *occ.shape[-2:])
    d = np.stack([clearance_map(o, resolution) for o in flat]).reshape(occ.shape)
    return (np.minimum(d, CLEARANCE_CLIP) / CLEARANCE_CLIP).astype(np.float32)


def map_tensor(concentration, auxiliary, occupancy, size: tuple[int, int] | None, inputs: tuple[str, ...],
               resolution: float) -> torch.Tensor:
    """The ``inputs`` channels as (L, K, H, W) float32 ((K, H, W) for one layout), resampled
    bilinearly to ``size`` (H, W) when given; ``resolution`` (m per cell) of the rasters is needed
    for ``clearance``."""
    unknown = sorted(set(inputs) - set(MAP_INPUTS))
    if unknown:
        raise ValueError(f"map inputs {unknown} are unknown; choose from {list(MAP_INPUTS)}")
    make = {"concentration": lambda: adapt_concentration(concentration),
            "auxiliary": lambda: adapt_concentration(auxiliary),
            "occupancy": lambda: np.asarray(occupancy, dtype=np.float32),
            "clearance": lambda: clearance_channel(occupancy, resolution)}
    maps = np.stack([make[name]() for name in inputs], axis=-3)
    t = torch.from_numpy(np.ascontiguousarray(maps))
    squeeze = t.ndim == 3
    if squeeze:
        t = t[None]
    if size is not None and tuple(t.shape[-2:]) != tuple(size):
        t = F.interpolate(t, size=tuple(size), mode="bilinear", align_corners=False)
    return t[0] if squeeze else t
