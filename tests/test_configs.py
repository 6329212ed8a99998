"""Every committed config composes, and what it names instantiates."""

import dataclasses
from pathlib import Path

import hydra
import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from smelldiff.eval.runner import compose_suite
from smelldiff.world import load_room, room_from_dict

CONF = Path(__file__).resolve().parents[1] / "conf"


def group_options(group):
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


@pytest.mark.parametrize("suite", group_options("suite"))
def test_eval_config_composes_and_instantiates(suite, tmp_path):
    required = {"learning_curve": [f"suite.run_dir={tmp_path}"]}  # suites with a mandatory (???) key
    obj = compose_suite(suite, [f"out_dir={tmp_path}", *required.get(suite, [])])
    assert callable(obj.run)
    entry = OmegaConf.load(CONF / "suite" / f"{suite}.yaml")
    assert type(obj).__module__ + "." + type(obj).__name__ == entry._target_


@pytest.mark.parametrize("suite", group_options("suite"))
def test_suite_settings_live_only_in_their_config(suite):
    """A suite dataclass declares no defaults, so conf/suite/<name>.yaml is the one place of each setting."""
    cls = hydra.utils.get_class(OmegaConf.load(CONF / "suite" / f"{suite}.yaml")._target_)
    defaulted = [f.name for f in dataclasses.fields(cls)
                 if f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING]
    assert not defaulted, f"{cls.__name__} restates defaults of conf/suite/{suite}.yaml: {defaulted}"


def test_composed_suite_takes_overrides():
    suite = compose_suite("source_correction", ["suite.rooms_spacing=1.0", "seed=3"])
    assert suite.rooms_spacing == 1.0 and suite.study.seed == 3  # ${seed} reaches the composed study


@pytest.mark.parametrize("world", group_options("world"))
def test_world_configs_compose_and_load(world):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("eval", overrides=[f"+world={world}"])
    room = room_from_dict(OmegaConf.to_container(cfg.world), world)
    assert room.to_dict() == load_room(world).to_dict()


def test_train_config_composes_and_needs_a_model():
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("train", overrides=["model=v4", "data=procedural_tiny"], return_hydra_config=True)
        assert cfg.trainer._target_ == "lightning.pytorch.Trainer"
        with pytest.raises(Exception, match="You must specify 'model'"):  # Hydra's own error for a ??? group
            compose("train", overrides=["data=procedural_tiny"])


def test_config_typo_is_reported():
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        with pytest.raises(Exception, match="suite"):
            compose("eval", overrides=["suite=no_such_suite"])


def test_every_config_group_is_composed_or_read():
    """A group nobody composes (defaults list) or reads (code) is dead configuration."""
    texts = [p.read_text() for p in CONF.rglob("*.yaml")]
    texts += [p.read_text() for p in (Path(__file__).resolve().parents[1] / "smelldiff").rglob("*.py")]
    blob = "\n".join(texts)
    for group in sorted(p.name for p in CONF.iterdir() if p.is_dir() and p.name != "hydra"):  # hydra/: CLI only
        used = (f"/{group}@" in blob or f"- {group}:" in blob or f'"{group}"' in blob
                or f"/ \"{group}\"" in blob or f"override /{group}" in blob)
        assert used, f"conf/{group}/ is composed by no config and read by no code"


def _nodes_with_targets(node, where):
    if isinstance(node, dict):
        if str(node.get("_target_", "")).startswith("smelldiff."):
            yield where, node
        for key, value in node.items():
            yield from _nodes_with_targets(value, f"{where}.{key}")
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _nodes_with_targets(value, f"{where}[{i}]")


def _plain(value):
    return [_plain(v) for v in value] if isinstance(value, tuple | list) else value


def test_no_config_entry_restates_a_default_of_its_target():
    """An entry sets only what differs from the code it instantiates (the code holds the defaults)."""
    import inspect

    import yaml

    entries = [(p.relative_to(CONF).as_posix(), yaml.safe_load(p.read_text())) for p in sorted(CONF.rglob("*.yaml"))]
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):  # ... and after composition
        for suite in group_options("suite"):
            cfg = compose("eval", overrides=[f"suite={suite}"])
            entries.append((f"eval suite={suite}", OmegaConf.to_container(cfg.suite)))
    restated = []
    for name, entry in entries:
        for where, node in _nodes_with_targets(entry, name):
            params = inspect.signature(hydra.utils.get_class(node["_target_"])).parameters
            restated += [f"{where}.{k}" for k, v in node.items()
                         if k in params and params[k].default is not inspect.Parameter.empty
                         and _plain(params[k].default) == _plain(v)]
    assert not restated, f"config values equal to the code's defaults: {restated}"


def test_compose_suite_inside_a_running_hydra_uses_its_search_path():
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        suite = compose_suite("world_maps", ["suite.lane_spacing=0.25"])
    assert suite.lane_spacing == 0.25
    assert suite.sweep_height == OmegaConf.load(CONF / "suite" / "world_maps.yaml").sweep_height
