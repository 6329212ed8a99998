"""The mission suites through eval.py on tiny settings, and the mission room's place in the layers."""

import ast
import csv
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def run_eval(suite, out, *overrides):
    proc = subprocess.run([sys.executable, "eval.py", f"suite={suite}", f"out_dir={out}",
                           f"hydra.run.dir={out / 'hydra'}", *overrides],
                          cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]


def test_nothing_in_the_mission_room_imports_the_evaluation_layer():
    for path in (ROOT / "smelldiff" / "mission").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else (
                [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not any(n.startswith(("smelldiff.eval", "smelldiff.data", "smelldiff.training")) for n in names), \
                f"{path.name} imports {names}"


def test_source_inference_suite_on_a_small_study(tmp_path):
    out = tmp_path / "si"
    run_eval("source_inference", out, "suite.study.inlets=[0.5]", "suite.study.spacing=2.0",
             f"suite.study_dir={tmp_path / 'studies'}", "suite.floors=[0.2,0.35]", "suite.temperatures=[0.01,1]",
             "suite.workers=1", "suite.progress=false")
    for name in ("table.md", "table.csv", "table.tex", "per_case.csv", "calibration.csv", "chosen.md",
                 "paper_vs_ours.md", "error_cdf.png"):
        assert (out / name).exists(), name
    rows = {(r["split"], r["method"]): r for r in csv.DictReader((out / "table.csv").open())}
    peak, ours = rows["all", "smoothed sweep peak"], rows["all", "posterior mode (ours)"]
    assert int(ours["n"]) == 8 and float(ours["mean_m"]) < float(peak["mean_m"])
    assert len(list(csv.DictReader((out / "calibration.csv").open()))) == 4


@pytest.mark.slow
def test_missions_suite_on_two_missions(tmp_path):
    out = tmp_path / "missions"
    run_eval("missions", out, "suite.count=2", "suite.splits=[development,test]", "suite.workers=1",
             "~suite.planners.diffusion", "suite.progress=false",
             "suite.families=[{name: reference_room, world: reference_room, flow: potential}]",
             "suite.mission.sweep.spin_up=30.0")
    rows = list(csv.DictReader((out / "per_case.csv").open()))
    assert len(rows) == 2 * 3  # two missions, three goals, one planner
    assert {r["goal"] for r in rows} == {"smoothed peak", "ours", "oracle"}
    for r in rows:
        if r["goal"] == "oracle":
            assert float(r["source_error_m"]) == 0.0 and r["success"] == "True"
    assert (out / "table.md").exists() and (out / "arrival_cdf.png").exists() and (out / "timings.md").exists()
