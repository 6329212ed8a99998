"""Reading one committed config entry, ``conf/<group>/<name>.yaml``, from package code (in a Hydra run or not).

One way for each kind of entry: an entry that builds an object (it has a ``_target_``) is composed
by Hydra and instantiated, :func:`build_entry` (:func:`compose_entry` gives the composed dict for a
caller that builds it later, as the planner's command does; a data-set spec, whose paths come
from the run, is instantiated by :func:`smelldiff.data.generate.dataset_spec`); an entry that is
data (the gas catalogue, request sets, probes) is read as YAML, :func:`config_entry`.
"""

from __future__ import annotations

import copy
from functools import lru_cache
from importlib import resources
from pathlib import Path

import yaml


class _UniqueKeyLoader(yaml.SafeLoader):
    """yaml.SafeLoader that refuses a mapping holding one key twice (safe_load keeps the last one,
    so a second ``obstacles:`` would silently drop the first list)."""


def _unique_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    keys = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in keys:
            raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
        keys.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _unique_mapping)


MAX_YAML_NODES = 1_000_000  # the expanded size a YAML document may reach (aliases counted where used)


def _expanded_size(root: yaml.Node) -> int:
    """Nodes of the document with every alias expanded, counted without expanding them (memoised
    over the node graph; an alias bomb is a small graph whose expansion is exponential)."""
    sizes: dict[int, int] = {}

    def size(node: yaml.Node) -> int:
        if id(node) in sizes:
            return sizes[id(node)]
        sizes[id(node)] = 1  # a recursive alias counts once (PyYAML refuses it when constructing)
        children = node.value if isinstance(node, yaml.SequenceNode) else (
            [n for pair in node.value for n in pair] if isinstance(node, yaml.MappingNode) else [])
        sizes[id(node)] = 1 + sum(size(c) for c in children)
        return sizes[id(node)]

    return size(root)


def load_yaml(text: str):
    """``yaml.safe_load`` that raises yaml.YAMLError on a key given twice in one mapping, or on a
    document that expands (aliases) beyond :data:`MAX_YAML_NODES` nodes."""
    loader = _UniqueKeyLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        n = _expanded_size(node)
        if n > MAX_YAML_NODES:
            raise yaml.YAMLError(f"the document expands to {n:.3g} nodes through its aliases, more than the "
                                 f"{MAX_YAML_NODES} allowed")
        return loader.construct_document(node)
    finally:
        loader.dispose()


def conf_dir() -> Path:
    """The package's config folder (``smelldiff/conf``; ``conf`` in a checkout links to it)."""
    return Path(str(resources.files("smelldiff") / "conf"))


def config_names(group: str) -> list[str]:
    """The entries of one config group."""
    return sorted(p.stem for p in (conf_dir() / group).glob("*.yaml"))


def entry_path(group: str, name: str, error: type[ValueError] = ValueError) -> Path:
    """``conf/<group>/<name>.yaml``; a name that is not one of the group's entries (a path that
    leaves the group's folder, ``../planner/astar``, included) is ``error`` listing the known ones."""
    path = conf_dir() / group / f"{name}.yaml"
    if (not isinstance(name, str) or "/" in name or "\\" in name or name.startswith(".") or not name
            or not path.is_file()):
        raise error(f"unknown {group} config {name!r}; known: {config_names(group)}")
    return path


def config_entry(group: str, name: str, error: type[ValueError] = ValueError) -> dict:
    """The mapping in ``conf/<group>/<name>.yaml``; an unknown name is ``error`` listing the known ones."""
    path = entry_path(group, name, error)
    try:
        return load_yaml(path.read_text())
    except yaml.YAMLError as err:
        raise error(f"{path}: not valid YAML ({err})") from None


def compose_entry(group: str, name: str, overrides: list[str] | None = None, error: type[ValueError] = ValueError):
    """``conf/<group>/<name>.yaml`` composed by Hydra (its defaults list included) with command-line
    style ``overrides`` relative to the entry, as a resolved plain dict ready for
    ``hydra.utils.instantiate``. An override either picks an option of the entry's defaults list
    (``planner=diffusion``) or sets a value (``flow.speed=1.0``, YAML-typed; a leading ``+`` is
    accepted, ``~key`` removes one), also one that the file leaves at its target's default: the
    target's signature then checks the name when it is built. An unknown entry or a malformed
    override is ``error`` naming it. Without overrides an entry is composed once per process (Hydra's
    compose takes 0.1 s) and each call gets its own copy."""
    if not overrides:
        return copy.deepcopy(_composed(group, name, error))
    return _compose(group, name, overrides, error)


@lru_cache(maxsize=64)
def _composed(group: str, name: str, error: type[ValueError]) -> dict:
    return _compose(group, name, None, error)


def _compose(group: str, name: str, overrides: list[str] | None, error: type[ValueError]) -> dict:
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from hydra.errors import HydraException
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    entry_path(group, name, error)
    # a choice of the entry's defaults list ("planner=diffusion" for "/planner@planner: astar") is
    # spelled as Hydra addresses it from the primary config: planner@<group>.planner=diffusion
    choices = {}
    for item in config_entry(group, name, error).get("defaults", []):
        if isinstance(item, dict):
            (key,) = item
            target, _, alias = key.lstrip("/").partition("@")
            choices[alias or target] = target
    picks, values = [], []
    for o in overrides or []:
        key, eq, value = o.partition("=")
        bare = key.lstrip("+~")
        if not bare or (not eq and not key.startswith("~")):
            raise error(f"{group} override {o!r} is not KEY=VALUE or ~KEY")
        if eq and bare in choices and key == bare:
            picks.append(f"{choices[bare]}@{group}.{bare}={value}")
        else:
            values.append((bare, key.startswith("~"), value))
    running = GlobalHydra.instance().hydra  # inside a Hydra run (eval.py, train.py): set aside, then back
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(conf_dir().resolve()), version_base="1.3"):
            cfg = compose(config_name=f"{group}/{name}", overrides=picks)[group]
        OmegaConf.set_struct(cfg, False)
        for key, remove, value in values:
            if remove:
                parent, _, leaf = key.rpartition(".")
                node = OmegaConf.select(cfg, parent) if parent else cfg
                if node is None or leaf not in node:
                    raise error(f"{group} override ~{key}: no such setting")
                del node[leaf]
            else:
                OmegaConf.update(cfg, key, yaml.safe_load(value) if value else value, merge=True)
    except (HydraException, OmegaConfBaseException, yaml.YAMLError) as err:
        raise error(f"{group} config {name!r} with overrides {overrides}: {err}") from None
    finally:
        GlobalHydra.instance().hydra = running
    return OmegaConf.to_container(cfg, resolve=True)


def _plain(value) -> bool:
    """Whether ``value`` is what a YAML config can hold (None, bool, number, text, lists, mappings)."""
    if isinstance(value, (list, tuple)):
        return all(map(_plain, value))
    if isinstance(value, dict):
        return all(isinstance(k, str) and _plain(v) for k, v in value.items())
    return value is None or isinstance(value, (bool, int, float, str))


def override(key: str, value) -> str:
    """One :func:`compose_entry` override, ``KEY=VALUE``, with a Python ``value`` written as YAML."""
    text = yaml.safe_dump(value, default_flow_style=True, width=10**9)
    return f"{key}={text.removesuffix(chr(10) + '...' + chr(10)).strip()}"


def build_entry(group: str, name: str, overrides: dict | list[str] | None = None, error: type[ValueError] = ValueError):
    """The object of ``conf/<group>/<name>.yaml``, composed by :func:`compose_entry` and built by
    ``hydra.utils.instantiate``: this is how the package reads every config that builds an object.
    ``overrides``: ``KEY=VALUE`` strings (as on the command line, merged into the entry), or
    {setting: value}, each replacing the entry's setting whole. A setting the target does not take
    is ``error`` naming the known ones; an error the target raises is raised unwrapped."""
    import inspect

    import hydra
    from hydra.errors import InstantiationException

    if isinstance(overrides, dict):
        for key, value in overrides.items():
            if not _plain(value):
                raise error(f"{group} setting {key}: a config holds plain values (numbers, text, lists, "
                            f"mappings), got {type(value).__name__}")
        cfg = compose_entry(group, name, None, error) | overrides
    else:
        cfg = compose_entry(group, name, overrides, error)
    target = cfg.get("_target_")
    if target is None:
        raise error(f"conf/{group}/{name}.yaml has no _target_: it builds no object")
    params = inspect.signature(hydra.utils.get_object(target)).parameters
    if not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        unknown = sorted(k for k in set(cfg) - set(params) if not k.startswith("_"))
        if unknown:
            raise error(f"unknown {group} settings {unknown}; known: {sorted(params)}")
    try:
        return hydra.utils.instantiate({"_convert_": "all", **cfg})  # plain lists and dicts in the object
    except InstantiationException as err:
        raise (err.__cause__ if isinstance(err.__cause__, Exception) else err) from None
