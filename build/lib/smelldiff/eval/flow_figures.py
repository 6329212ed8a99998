"""Figures of flow fields: speed with streamlines and the room's obstacles."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from smelldiff.flow.field import FlowField
from smelldiff.world.room import Room


def draw_flow(ax, flow: FlowField, room: Room, title: str, vmax: float | None = None):
    """Speed (colour) and streamlines of a 2-D flow on ``ax``; returns the image artist."""
    grid = flow.grid
    x, y = grid.axis_centres("x"), grid.axis_centres("y")
    speed = np.where(flow.fluid, flow.speed(), np.nan)
    im = ax.imshow(speed, origin="lower", extent=(0, grid.extent[0], 0, grid.extent[1]), cmap="viridis",
                   vmin=0, vmax=vmax)
    ax.streamplot(x, y, flow.velocity[..., 0], flow.velocity[..., 1], density=1.6, color="white", linewidth=0.5,
                  arrowsize=0.6)
    for (x0, y0), (x1, y1) in room.boxes(planar=True):
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="0.3"))
    for o, colour in [(o, "tab:blue") for o in room.inlets] + [(o, "tab:red") for o in room.outlets]:
        a, b = o.span
        xs, ys = {"west": ([0, 0], [a, b]), "east": ([room.size[0]] * 2, [a, b]),
                  "south": ([a, b], [0, 0]), "north": ([a, b], [room.size[1]] * 2)}[o.wall]
        ax.plot(xs, ys, color=colour, lw=4, solid_capstyle="butt")
    ax.set_title(title)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_xlim(0, grid.extent[0])
    ax.set_ylim(0, grid.extent[1])
    return im


def plot_flows(flows: list[tuple[str, FlowField]], room: Room, out: Path) -> Path:
    """One panel per (title, flow), stacked vertically, each with its own speed colour bar."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    aspect = room.size[1] / room.size[0]
    fig, axes = plt.subplots(len(flows), 1, figsize=(8, len(flows) * (8 * aspect + 0.8)), constrained_layout=True,
                             squeeze=False)
    for ax, (title, flow) in zip(axes[:, 0], flows, strict=True):
        im = draw_flow(ax, flow, room, title)
        fig.colorbar(im, ax=ax, label="speed (m/s)", shrink=0.9)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
