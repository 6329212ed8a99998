"""The mission room's place in the layers."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_nothing_in_the_mission_room_imports_the_evaluation_layer():
    for path in (ROOT / "smelldiff" / "mission").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else (
                [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not any(n.startswith(("smelldiff.eval", "smelldiff.data", "smelldiff.training")) for n in names), \
                f"{path.name} imports {names}"
