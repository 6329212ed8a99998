"""Figures of concentration planes: one panel per gas with the room's obstacles and the source."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from smelldiff.world.fields import GridField
from smelldiff.world.room import Room


def plot_gas_planes(planes: dict[str, GridField], sources: dict[str, np.ndarray], room: Room, out: Path,
                    title: str = "") -> Path:
    """A grid of panels, one per gas: ppm at the plane, obstacles, and the true source(s) marked."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    n = len(planes)
    cols = 2 if n > 1 else 1
    rows = int(np.ceil(n / cols))
    aspect = room.size[1] / room.size[0]
    fig, axes = plt.subplots(rows, cols, figsize=(6.5 * cols, rows * (6.5 * aspect + 0.9)), constrained_layout=True,
                             squeeze=False)
    extent = (0, room.size[0], 0, room.size[1])
    for ax, (gas, plane) in zip(axes.ravel(), planes.items(), strict=False):
        im = ax.imshow(plane.values, origin="lower", extent=extent, cmap="magma")
        for (x0, y0), (x1, y1) in room.boxes(planar=True):
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor="none", edgecolor="cyan", lw=1))
        src = np.atleast_2d(sources[gas])
        ax.plot(src[:, 0], src[:, 1], marker="*", color="lime", ms=12, ls="none", label="source")
        z = plane.meta.get("averaging", {}).get("z", plane.meta.get("z", ""))
        ax.set_title(f"{gas} (z = {z} m)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        fig.colorbar(im, ax=ax, label="ppm", shrink=0.85)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    if title:
        fig.suptitle(title)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out
