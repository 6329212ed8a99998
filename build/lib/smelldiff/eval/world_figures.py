"""Figures of a room's planning rasters: occupancy, inflated occupancy and clearance."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from smelldiff.world.occupancy import PlanningMaps


def plot_planning_maps(maps: PlanningMaps, out: Path, sweep: np.ndarray | None = None) -> Path:
    """Write a three-panel PNG (occupancy, inflation, clearance) and return its path.

    Parameters
    ----------
    maps
        The room's planning rasters.
    out
        PNG file to write (parent folders are created).
    sweep
        Optional (K, >=2) serpentine sweep waypoints in m, drawn over the inflation panel.
    """
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    extent = (0.0, maps.grid.extent[0], 0.0, maps.grid.extent[1])
    aspect = maps.grid.extent[1] / maps.grid.extent[0]
    fig, axes = plt.subplots(1, 3, figsize=(15, 15 * aspect / 3 + 1.2), constrained_layout=True)
    axes[0].imshow(maps.occupancy, origin="lower", extent=extent, cmap="Greys", vmin=0, vmax=1)
    axes[0].set_title("occupancy (walls included)")
    axes[1].imshow(maps.inflated.astype(int) + maps.occupancy, origin="lower", extent=extent,
                   cmap="Greys", vmin=0, vmax=2)
    axes[1].set_title(f"inflated by {maps.inflation} cells ({maps.room.robot_radius} m radius)")
    if sweep is not None:
        axes[1].plot(sweep[:, 0], sweep[:, 1], lw=0.8, color="tab:blue", label="serpentine sweep")
        axes[1].legend(loc="upper right", fontsize=7)
    im = axes[2].imshow(maps.clearance, origin="lower", extent=extent, cmap="viridis")
    axes[2].set_title("clearance D to original occupied cells (m)")
    fig.colorbar(im, ax=axes[2], shrink=0.8)
    for ax in axes:
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    fig.suptitle(maps.room.name)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
