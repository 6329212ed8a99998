"""Run one evaluation suite from a composed eval config."""

from __future__ import annotations

from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf


def run_suite(cfg: DictConfig) -> dict:
    """Instantiate ``cfg.suite``, run it into ``cfg.out_dir`` and save the resolved config there.

    Suites draw randomness only from seeds in their own config (``seed`` is interpolated there),
    never from global state. Returns the suite's result mapping (what a multirun collects).
    """
    out_dir = Path(cfg.out_dir)
    overrides = []
    if HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN:
        job = HydraConfig.get().job
        out_dir = out_dir / f"job_{job.num}"  # one folder per multirun job; overrides recorded beside
        overrides = list(HydraConfig.get().overrides.task)
    out_dir.mkdir(parents=True, exist_ok=True)
    if overrides:
        (out_dir / "overrides.txt").write_text("\n".join(overrides) + "\n")
    suite_cfg = OmegaConf.to_container(cfg.suite, resolve=True)
    suite = hydra.utils.instantiate(suite_cfg, _convert_="all")
    result = suite.run(out_dir)
    (out_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    print(f"suite results written to {out_dir}")
    return result
