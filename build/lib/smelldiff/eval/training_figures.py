"""Training curves of a released checkpoint (from the history in its metadata)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt


def plot_training_history(history: dict, out: Path, title: str = "") -> Path:
    """Validation loss (and train loss per epoch) against training steps, left; raw segment validity, right."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.6), constrained_layout=True)
    for key, label in (("val/loss", "validation loss (EMA)"), ("train/loss_epoch", "train loss")):
        if history.get(key):
            e, v = zip(*history[key], strict=True)
            ax.plot(e, v, marker="o", label=label)
    ax.set_xlabel("training step")
    ax.set_ylabel("noise-prediction MSE")
    ax.legend()
    if history.get("val/raw_segment_validity"):
        e, v = zip(*history["val/raw_segment_validity"], strict=True)
        bx.plot(e, v, marker="o", color="tab:green")
    bx.set_xlabel("training step")
    bx.set_ylabel("raw segment validity (val batch)")
    fig.suptitle(title)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out
