"""Training entry point: ``python train.py model=NAME data=NAME [overrides]`` (Hydra, multirun ready)."""

import hydra
from omegaconf import DictConfig


@hydra.main(version_base="1.3", config_path="conf", config_name="train")
def main(cfg: DictConfig) -> dict:
    import matplotlib

    matplotlib.use("Agg")  # files only; the package itself never picks a backend
    from smelldiff.training import train

    return train(cfg)


if __name__ == "__main__":
    main()
