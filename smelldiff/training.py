"""Lightning training from a composed train config (used by ``train.py``)."""

from __future__ import annotations

import hydra
import lightning as L
from omegaconf import DictConfig


class TrainConfigError(ValueError):
    """A train config that names no model or no data."""


def train(cfg: DictConfig) -> dict:
    """Instantiate data, model, callbacks, logger and trainer from ``cfg``; fit; return metrics.

    ``cfg.ckpt_path`` resumes from a Lightning checkpoint (optimizer and loop state included).
    """
    for group in ("model", "data"):
        if cfg.get(group) is None:
            raise TrainConfigError(
                f"train config has no {group}: pass {group}=<name> with a config from conf/{group}/"
            )
    L.seed_everything(int(cfg.seed), workers=True)
    datamodule = hydra.utils.instantiate(cfg.data)
    model = hydra.utils.instantiate(cfg.model)
    callbacks = [hydra.utils.instantiate(c) for c in (cfg.get("callbacks") or {}).values()]
    logger = hydra.utils.instantiate(cfg.logger) if cfg.get("logger") else False
    trainer = hydra.utils.instantiate(cfg.trainer, callbacks=callbacks, logger=logger)
    trainer.fit(model, datamodule=datamodule, ckpt_path=cfg.get("ckpt_path"))
    return {k: float(v) for k, v in trainer.callback_metrics.items()}
