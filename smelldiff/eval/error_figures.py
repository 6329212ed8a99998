"""Empirical CDFs of errors, one curve per method (the missions' arrival, the study's source error)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def plot_error_cdfs(path: Path, series: dict[str, np.ndarray], xlabel: str, ylabel: str, xmax: float,
                    mark: float = 0.5, mark_style: str = "--", styles: tuple[str, ...] = ("-",),
                    figsize: tuple[float, float] = (5.5, 3.8), legend_size: float | None = None) -> Path:
    """Write the CDF of each ``series`` {label: errors (m)} to ``path`` (empty series are left out),
    with a vertical line at ``mark`` m."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=figsize)
    for i, (label, errors) in enumerate(series.items()):
        e = np.sort(np.asarray(errors, dtype=float))
        if len(e):
            ax.plot(e, np.arange(1, len(e) + 1) / len(e), styles[i % len(styles)], label=label)
    ax.axvline(mark, color="0.6", lw=0.8, ls=mark_style)
    ax.set_xlim(0, xmax)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(loc="lower right", fontsize=legend_size)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
