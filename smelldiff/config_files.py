"""Reading one committed config entry, ``conf/<group>/<name>.yaml``, outside a Hydra run."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import yaml


def conf_dir() -> Path:
    """The package's config folder (``smelldiff/conf``; ``conf`` in a checkout links to it)."""
    return Path(str(resources.files("smelldiff") / "conf"))


def config_names(group: str) -> list[str]:
    """The entries of one config group."""
    return sorted(p.stem for p in (conf_dir() / group).glob("*.yaml"))


def config_entry(group: str, name: str, error: type[ValueError] = ValueError) -> dict:
    """The mapping in ``conf/<group>/<name>.yaml``; an unknown name is ``error`` listing the known ones."""
    path = conf_dir() / group / f"{name}.yaml"
    if not path.exists():
        raise error(f"unknown {group} config {name!r}; known: {config_names(group)}")
    return yaml.safe_load(path.read_text())


def settings(group: str, name: str, cls, overrides: dict, error: type[ValueError] = ValueError):
    """``cls`` built from ``conf/<group>/<name>.yaml`` (its ``_target_`` dropped) with ``overrides``
    applied; an override the entry does not have is ``error`` naming the known settings."""
    data = {k: v for k, v in config_entry(group, name, error).items() if k != "_target_"}
    unknown = set(overrides) - set(data)
    if unknown:
        raise error(f"unknown {group} settings {sorted(unknown)}; known: {sorted(data)}")
    return cls(**(data | overrides))
