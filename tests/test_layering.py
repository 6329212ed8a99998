"""The layers of DESIGN.md ("Layers"): a room imports only from its own layer or lower ones, folders
import each other in one direction only, and no two modules import each other (lazily or not).
Also: the planner and the sampler path load neither the data-set room nor Lightning (checked in a
fresh interpreter)."""

import ast
import functools
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "smelldiff"
# DESIGN.md, "Layers": the room (a top-level module or folder of the package) -> its layer
LAYERS = {"": 1, "world": 1, "config_files": 1, "cache": 1, "versioned_files": 1, "output_dirs": 1,
          "flow": 2, "diffusion": 2, "dispersion": 3, "planning": 3, "sensing": 4, "execution": 4,
          "mapping": 5, "correction": 5, "graph": 6, "mission": 7, "data": 8, "training": 8,
          "training_curves": 8, "diffusion training": 8, "eval": 9, "cli": 10, "entry": 10}
# the training half of diffusion/ (Lightning) is the room "diffusion training"; the rest is inference
TRAINING_MODULES = {"smelldiff.diffusion.datamodule", "smelldiff.diffusion.lightning_module",
                    "smelldiff.diffusion.distillation"}


@functools.cache
def _modules() -> dict[str, set[str]]:
    """Every package module -> the package modules it imports anywhere in its source."""
    paths = {".".join(p.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__"): p
             for p in PACKAGE.rglob("*.py")}
    out = {}
    for mod, path in paths.items():
        found = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                found |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                found |= {node.module} | {f"{node.module}.{a.name}" for a in node.names}
        out[mod] = {m for m in found if m in paths and m != mod}
    return out


def _room(module: str) -> str:
    parts = module.split(".")
    return "diffusion training" if module in TRAINING_MODULES else (parts[1] if len(parts) > 1 else "")


def _layer(module: str) -> int:
    room = _room(module)
    assert room in LAYERS, f"{module}: room {room!r} has no layer in DESIGN.md; add it there and here"
    return LAYERS[room]


def test_no_module_imports_a_higher_layer():
    upward = [f"{m} (layer {_layer(m)}) imports {d} (layer {_layer(d)})"
              for m, deps in _modules().items() for d in sorted(deps) if _layer(d) > _layer(m)]
    assert upward == []


def test_folders_import_each_other_in_one_direction():
    edges = {(_room(m), _room(d)) for m, deps in _modules().items() for d in deps if _room(m) != _room(d)}
    both = sorted((a, b) for a, b in edges if (b, a) in edges and a < b and "" not in (a, b))
    assert both == []


def test_no_import_cycle_between_modules():
    graph = {m: {d for d in deps if not _is_package(d)} for m, deps in _modules().items()}  # a package's
    # __init__ is imported with any of its modules, so an arrow to it is no arrow back
    state: dict[str, int] = {}
    cycles = []

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            path = [*stack, node]
            if state.get(nxt) == 1:  # on the current path: a cycle back to it
                cycles.append(" -> ".join([*path[path.index(nxt):], nxt]))
            elif nxt not in state:
                visit(nxt, path)
        state[node] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [])
    assert cycles == []


def _is_package(module: str) -> bool:
    return (PACKAGE.parent / module.replace(".", "/") / "__init__.py").is_file()


@pytest.mark.parametrize("module", ["smelldiff.planning.diffusion", "smelldiff.diffusion.models",
                                    "smelldiff.diffusion.sampling", "smelldiff.diffusion.step_backends"])
def test_planner_path_imports_no_data_room_and_no_lightning(module):
    code = (f"import json, sys, {module}; "
            "print(json.dumps(sorted(m for m in sys.modules if m.startswith(('smelldiff.data', 'lightning', "
            "'smelldiff.eval')))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []


def test_numba_cache_folder_follows_the_kernel_sources(tmp_path):
    import smelldiff

    uses_numba = {p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py")
                  if any(line.startswith(("import numba", "from numba")) for line in p.read_text().splitlines())}
    assert set(smelldiff.NUMBA_MODULES) == uses_numba  # the cache key reads exactly these
    code = "import os, smelldiff; print(os.environ['NUMBA_CACHE_DIR'])"
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["SMELLDIFF_CACHE"] = str(tmp_path)
    first = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    again = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert first.stdout == again.stdout and first.stdout.startswith(str(tmp_path / "numba"))
    chosen = subprocess.run([sys.executable, "-c", code], env={**env, "NUMBA_CACHE_DIR": str(tmp_path / "mine")},
                            capture_output=True, text=True, check=True)
    assert chosen.stdout.strip() == str(tmp_path / "mine")  # the user's choice wins
