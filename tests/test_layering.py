"""Rooms import only from rooms to their left: the planner and the sampler path load neither the
data-set room nor Lightning (checked in a fresh interpreter)."""

import json
import subprocess
import sys

import pytest


@pytest.mark.parametrize("module", ["smelldiff.planning.diffusion", "smelldiff.diffusion.models",
                                    "smelldiff.diffusion.sampling", "smelldiff.diffusion.step_backends"])
def test_planner_path_imports_no_data_room_and_no_lightning(module):
    code = (f"import json, sys, {module}; "
            "print(json.dumps(sorted(m for m in sys.modules if m.startswith(('smelldiff.data', 'lightning', "
            "'smelldiff.eval')))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []
