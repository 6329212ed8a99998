"""End-to-end runs of the eval suites through eval.py on their committed configs."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def run_eval(suite, out, *overrides):
    proc = subprocess.run([sys.executable, "eval.py", f"suite={suite}", f"out_dir={out}",
                           f"hydra.run.dir={out / 'hydra'}", *overrides],
                          cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]


def test_source_estimation_suite(tmp_path):
    out = tmp_path / "se"
    run_eval("source_estimation", out)
    for name in ("table.md", "table.csv", "table.tex", "ethanol_table.md", "ablation_table.md", "per_case.csv",
                 "paper_vs_ours.md", "sweep_maps.png"):
        assert (out / name).exists(), name
    table = (out / "table.md").read_text()
    assert "smoothed peak" in table and "field-peak displacement" in table and "carbon_monoxide" in table
    assert "\\toprule" in (out / "table.tex").read_text()


@pytest.mark.slow
def test_flow_crosscheck_suite(tmp_path):
    run_eval("flow_crosscheck", tmp_path / "fc")
    assert "openfoam" in (tmp_path / "fc" / "table.md").read_text()


def test_language_suite_meets_the_held_out_target(tmp_path):
    out = tmp_path / "lang"
    run_eval("language", out)
    rows = {tuple(line.split(" | ")[:3]): line.split(" | ")[3].strip(" |")
            for line in (out / "table.md").read_text().splitlines() if line.startswith("| probe") or
            line.startswith("| integrated")}
    held = rows[("| probe held-out", "enriched + NNN", "minilm")]
    assert int(held.split("/")[0]) >= 8
    assert rows[("| integrated query test", "pipeline descriptions", "minilm")] == "9/9"
    assert (out / "graph_minilm.json").exists() and (out / "paper_vs_ours.md").exists()
