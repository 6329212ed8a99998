"""Figures of sweep maps: smoothed map, zones, estimates and the true source per gas."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

MARKERS = {"smoothed_peak": ("o", "lime"), "zone_centroid": ("s", "deepskyblue"),
           "plume_posterior": ("^", "orange"), "kernel_dmv_peak": ("D", "violet")}


def plot_sweep_maps(sweeps: dict, results: dict, sources: dict, room, out: Path, title: str = "") -> Path:
    """One panel per gas: smoothed sweep map, zone outlines, estimates, true source (star) and the
    true time-averaged field peak (x)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    n = len(sweeps)
    aspect = room.size[1] / room.size[0]
    fig, axes = plt.subplots(n, 1, figsize=(8, n * (8 * aspect + 0.9)), constrained_layout=True, squeeze=False)
    extent = (0, room.size[0], 0, room.size[1])
    for ax, (gas, sweep) in zip(axes[:, 0], sweeps.items(), strict=True):
        res = results[gas]
        im = ax.imshow(res["smooth"], origin="lower", extent=extent, cmap="magma")
        fig.colorbar(im, ax=ax, label="smoothed ppm", shrink=0.85)
        for (x0, y0), (x1, y1) in room.boxes(planar=True):
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor="0.4", edgecolor="white"))
        for zone in res["zones"]:
            mask = np.zeros(sweep.grid.shape)
            mask[tuple(zone.cells.T)] = 1
            ax.contour(sweep.grid.axis_centres("x"), sweep.grid.axis_centres("y"), mask, levels=[0.5],
                       colors="cyan", linewidths=1)
        for key, est in res["estimates"].items():
            m, c = MARKERS.get(key, ("x", "white"))
            ax.plot(*est.position, marker=m, color=c, ms=8, ls="none", label=key)
        src = np.asarray(sources[gas])
        ax.plot(src[0], src[1], marker="*", color="yellow", mec="k", ms=15, ls="none", label="true source")
        ax.plot(*res["field_peak"], marker="x", color="red", ms=10, ls="none", label="true field peak")
        ax.set_title(f"{gas}: {len(res['zones'])} zone(s)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.legend(fontsize=6, loc="upper right")
    if title:
        fig.suptitle(title)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out
