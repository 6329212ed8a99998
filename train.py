"""Training entry point: ``python train.py model=NAME data=NAME [overrides]`` (Hydra, multirun ready)."""

import sys
from pathlib import Path

import hydra
from hydra.errors import InstantiationException
from omegaconf import DictConfig


@hydra.main(version_base="1.3", config_path="conf", config_name="train")
def main(cfg: DictConfig) -> dict:
    import matplotlib

    matplotlib.use("Agg")  # files only; the package itself never picks a backend
    from smelldiff.training import train

    try:
        return train(cfg)
    except (ValueError, KeyError, FileNotFoundError, InstantiationException) as err:  # bad input: one line, exit 2
        print(f"{Path(__file__).name}: error: {err.__cause__ or err}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
