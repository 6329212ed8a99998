"""Loss curves of a training run: the release's ``training_curves.png`` and the loss panel of the
learning-curve suite's figure (one plotter for both)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

LOSS_SERIES = (("val/loss", "validation loss (EMA)"), ("train/loss_epoch", "train loss (epoch)"))


def loss_panel(ax, history: dict) -> None:
    """Validation and per-epoch train loss against training steps on ``ax`` (log scale);
    ``history``: {metric: [(step, value), ...]} as :func:`smelldiff.training.logged_metrics` gives."""
    for key, label in LOSS_SERIES:
        if history.get(key):
            steps, values = zip(*history[key], strict=True)
            ax.plot(steps, values, marker=".", label=label)
    ax.set_xlabel("training step")
    ax.set_ylabel("noise-prediction MSE")
    ax.set_yscale("log")
    ax.legend()


def plot_training_history(history: dict, out: Path, title: str = "") -> Path:
    """The loss panel, left; raw segment validity of the validation batch, right. Returns ``out``."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.6), constrained_layout=True)
    loss_panel(ax, history)
    if history.get("val/raw_segment_validity"):
        steps, values = zip(*history["val/raw_segment_validity"], strict=True)
        bx.plot(steps, values, marker="o", color="tab:green")
    bx.set_xlabel("training step")
    bx.set_ylabel("raw segment validity (val batch)")
    fig.suptitle(title)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out
