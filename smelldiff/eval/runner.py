"""Run one evaluation suite from a composed eval config.

A suite's settings have one home, ``conf/suite/<name>.yaml``: the suite dataclasses declare their
fields without defaults, so code that builds a suite outside ``eval.py`` composes it with
:func:`compose_suite` and sees the same values a command-line run does."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from smelldiff.output_dirs import claimed_folder


def run_suite(cfg: DictConfig) -> dict:
    """Instantiate ``cfg.suite``, run it into ``cfg.out_dir`` and save the resolved config there.

    Suites draw randomness only from seeds in their own config (``seed`` is interpolated there),
    never from global state. Returns the suite's result mapping (what a multirun collects).
    """
    seed = cfg.get("seed")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be a whole number >= 0, got {seed!r}")
    out_dir = Path(cfg.out_dir)
    overrides = []
    if HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN:
        job = HydraConfig.get().job
        out_dir = out_dir / f"job_{job.num}"  # one folder per multirun job; overrides recorded beside
        overrides = list(HydraConfig.get().overrides.task)
    suite = instantiate_suite(cfg)
    own = ()  # Hydra's run folder of this very run, when the user put it inside out_dir
    if HydraConfig.initialized():
        run_dir = Path(HydraConfig.get().runtime.output_dir).resolve()
        if out_dir.resolve() in run_dir.parents:
            own = (out_dir / run_dir.relative_to(out_dir.resolve()).parts[0],)
    with claimed_folder(out_dir, "out_dir", "eval.py", own):
        if overrides:
            (out_dir / "overrides.txt").write_text("\n".join(overrides) + "\n")
        result = suite.run(out_dir)
        (out_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    print(f"suite results written to {out_dir}")
    return result


def instantiate_suite(cfg: DictConfig):
    """The suite object of a composed eval config (interpolations resolved first)."""
    return hydra.utils.instantiate(OmegaConf.to_container(cfg.suite, resolve=True), _convert_="all")


def compose_suite(name: str, overrides: Sequence[str] = ()):
    """The suite ``conf/suite/<name>.yaml`` composed as ``python eval.py suite=<name> *overrides``
    composes it (``overrides`` are Hydra override strings, e.g. ``"suite.worlds=[reference_room]"``)."""
    from contextlib import nullcontext

    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    from smelldiff.config_files import conf_dir

    running = GlobalHydra.instance().is_initialized()  # inside a Hydra application: its search path is ours
    with nullcontext() if running else initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        return instantiate_suite(compose("eval", overrides=[f"suite={name}", *overrides]))
