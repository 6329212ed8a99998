"""Training entry point: ``python train.py model=NAME data=NAME [overrides]`` (Hydra, multirun ready)."""

import hydra
from omegaconf import DictConfig


@hydra.main(version_base="1.3", config_path="conf", config_name="train")
def main(cfg: DictConfig) -> dict:
    from smelldiff.entry import run_reporting
    from smelldiff.training import train

    return run_reporting(train, cfg, "train.py")


if __name__ == "__main__":
    main()
