"""The wheel carries the configs and the released checkpoints: installed from the wheel and run
outside the checkout, the package plans with a released model."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

def test_wheel_plans_with_released_models_outside_the_checkout(tmp_path):
    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(ROOT)],
                   check=True, capture_output=True, timeout=600)
    (wheel,) = wheels.glob("smelldiff-*.whl")
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(site), str(wheel)],
                   check=True, capture_output=True, timeout=600)
    code = ("import json, smelldiff; from smelldiff.planning.requests import plan_request; "
            "r = plan_request('planning_map', [1, 1], [9, 5], 'diffusion', None, {'model': 'v3', 'samples': 2}); "
            "print(json.dumps({'file': smelldiff.__file__, 'success': r.success}))")
    env = {**os.environ, "PYTHONPATH": str(site)}
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert result["success"] and result["file"].startswith(str(site))  # the wheel's copy, not the checkout
