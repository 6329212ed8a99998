"""Rooms import only from rooms to their left: the planner and the sampler path load neither the
data-set room nor Lightning (checked in a fresh interpreter)."""

import json
import os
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


def test_numba_cache_folder_follows_the_kernel_sources(tmp_path):
    code = "import os, smelldiff; print(os.environ['NUMBA_CACHE_DIR'])"
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["SMELLDIFF_CACHE"] = str(tmp_path)
    first = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    again = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert first.stdout == again.stdout and first.stdout.startswith(str(tmp_path / "numba"))
    chosen = subprocess.run([sys.executable, "-c", code], env={**env, "NUMBA_CACHE_DIR": str(tmp_path / "mine")},
                            capture_output=True, text=True, check=True)
    assert chosen.stdout.strip() == str(tmp_path / "mine")  # the user's choice wins
