"""Run every benchmark: ``python -m benchmarks [name ...]``; results go to results/benchmarks/."""

import importlib
import sys

BENCHMARKS = ["astar", "astar_movingai", "flow", "dispersion", "language", "dataset", "diffusion", "diffusion_deployed",
              "execution", "source_correction", "mission", "training"]


def main(names: list[str]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    for name in names or BENCHMARKS:
        if name not in BENCHMARKS:
            raise SystemExit(f"unknown benchmark {name!r}; choose from {BENCHMARKS}")
        importlib.import_module(f"benchmarks.{name}").main()


if __name__ == "__main__":
    main(sys.argv[1:])
