"""Evaluation entry point: ``python eval.py suite=NAME [overrides]`` (Hydra, multirun ready)."""

import hydra
from omegaconf import DictConfig


@hydra.main(version_base="1.3", config_path="conf", config_name="eval")
def main(cfg: DictConfig) -> dict:
    from smelldiff.entry import run_reporting
    from smelldiff.eval.runner import run_suite

    return run_reporting(run_suite, cfg, "eval.py")


if __name__ == "__main__":
    main()
