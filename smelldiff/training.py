"""Lightning training from a composed train config (used by ``train.py``)."""

from __future__ import annotations

import platform
import time
from pathlib import Path

import hydra
import lightning as L
import torch
from omegaconf import DictConfig, OmegaConf

from smelldiff.diffusion.inputs import PAPER_INPUTS

HISTORY_KEYS = ("val/loss", "val/raw_segment_validity", "train/loss_epoch")


def logged_metrics(run_dir: Path) -> dict[str, list[tuple[int, float]]]:
    """(step, value) series of every metric in the CSV logs under ``run_dir`` (every logger version,
    so a resumed run's logs join the first run's), sorted by step."""
    import csv

    out: dict[str, set] = {}
    for path in sorted(Path(run_dir).rglob("metrics.csv")):
        with path.open() as fh:
            for row in csv.DictReader(fh):
                for key, value in row.items():
                    if key not in ("epoch", "step") and value:
                        out.setdefault(key, set()).add((int(row["step"]), float(value)))
    return {k: sorted(v) for k, v in out.items()}


def _history(trainer) -> dict:
    """The release's history: :data:`HISTORY_KEYS` from every CSV log of the run, as [step, value]."""
    logger = trainer.logger
    root = Path(getattr(logger, "root_dir", "") or getattr(logger, "log_dir", "") or "")
    if not str(root) or not root.exists():
        return {}
    metrics = logged_metrics(root)
    return {k: [list(p) for p in metrics[k]] for k in HISTORY_KEYS if k in metrics}


def train(cfg: DictConfig) -> dict:
    """Instantiate data, model, callbacks, logger and trainer from ``cfg``; fit; release; return metrics.

    ``cfg.ckpt_path`` resumes from a Lightning checkpoint (optimizer and loop state included);
    ``cfg.release_dir`` writes the EMA weights as a released checkpoint with metadata.
    """
    epochs = cfg.trainer.get("max_epochs")
    if epochs is None or int(epochs) < 1:
        raise ValueError(f"trainer.max_epochs must be >= 1, got {epochs} (-1 would train without end)")
    ckpt = cfg.get("ckpt_path")
    if ckpt is not None:
        if "://" in str(ckpt) or not Path(ckpt).is_file():
            raise ValueError(f"ckpt_path {ckpt!r} must be a local checkpoint file; Lightning unpickles it, so "
                             "resume only from checkpoints you made")
    if cfg.get("release_dir"):
        from smelldiff.diffusion.release import check_release_dir

        check_release_dir(cfg.release_dir)  # a release that cannot be written fails now, not after training
    L.seed_everything(int(cfg.seed), workers=True)
    torch.set_num_threads(int(cfg.get("threads") or torch.get_num_threads()))
    datamodule = hydra.utils.instantiate(cfg.loader, _convert_="all")
    model = hydra.utils.instantiate(cfg.model, _convert_="all")
    callbacks = [hydra.utils.instantiate(c) for c in (cfg.get("callbacks") or {}).values()]
    logger = hydra.utils.instantiate(cfg.logger) if cfg.get("logger") else False
    trainer = hydra.utils.instantiate(cfg.trainer, callbacks=callbacks, logger=logger)
    t0 = time.perf_counter()
    trainer.fit(model, datamodule=datamodule, ckpt_path=cfg.get("ckpt_path"))
    seconds = time.perf_counter() - t0
    metrics = {k: float(v) for k, v in trainer.callback_metrics.items()}
    if cfg.get("release_dir") and trainer.is_global_zero:
        from smelldiff.diffusion.release import save_release

        m = cfg.model
        meta = {"diffusion_steps": int(m.n_steps), "beta_start": float(m.beta_start), "beta_end": float(m.beta_end),
                "map_size": list(m.map_size),
                "map_inputs": list(m.get("map_inputs") or PAPER_INPUTS), "training_steps": int(trainer.global_step),
                "epochs": int(trainer.current_epoch), **datamodule.counts(), "seed": int(cfg.seed),
                "training_time_s": seconds, "resumed_from": cfg.get("ckpt_path"),
                "hardware": {"machine": platform.machine(), "processor": platform.processor() or platform.machine(),
                             "torch_threads": torch.get_num_threads(),
                             "accelerator": type(trainer.accelerator).__name__, "devices": int(trainer.num_devices)},
                "final_val_loss": metrics.get("val/loss"), "final_raw_segment_validity":
                metrics.get("val/raw_segment_validity"), "history": _history(trainer),
                "config": OmegaConf.to_container(cfg.model, resolve=True),
                **(model.release_metadata() if hasattr(model, "release_metadata") else {})}
        save_release(cfg.release_dir, model.ema, m.architecture, OmegaConf.to_container(m.network, resolve=True), meta)
        from smelldiff.training_curves import plot_training_history

        plot_training_history(meta["history"], Path(cfg.release_dir) / "training_curves.png",
                              f"{m.architecture}: {meta['trajectories']} trajectories, {meta['training_steps']} steps")
    return metrics
