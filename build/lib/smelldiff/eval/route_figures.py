"""Figure of planned routes over a concentration field and the inflated obstacles."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np


def plot_routes(maps, concentration, routes: dict[str, np.ndarray], out: Path, title: str = "",
                marks: dict[str, np.ndarray] | None = None) -> Path:
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    ext = maps.grid.extent
    fig, ax = plt.subplots(figsize=(9, 9 * ext[1] / ext[0] + 0.6), constrained_layout=True)
    extent = (0, ext[0], 0, ext[1])
    im = ax.imshow(concentration, origin="lower", extent=extent, cmap="YlOrRd")
    ax.imshow(np.ma.masked_where(~maps.inflated, maps.inflated), origin="lower", extent=extent, cmap="Greys",
              vmin=0, vmax=1.2, alpha=0.6)
    for name, path in routes.items():
        ax.plot(path[:, 0], path[:, 1], lw=2, label=name)
    for name, p in (marks or {}).items():
        ax.plot(*np.asarray(p)[:2], marker="*", ms=14, ls="none", label=name)
    fig.colorbar(im, ax=ax, label="normalised concentration", shrink=0.8)
    ax.legend(fontsize=8, loc="upper right")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
