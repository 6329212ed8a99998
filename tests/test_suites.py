"""End-to-end runs of the eval suites through eval.py on their committed configs."""

import csv
import json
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


def test_language_suite_selects_the_configured_default_and_meets_the_targets(tmp_path):
    out = tmp_path / "lang"
    run_eval("language", out, "suite.encoders=[{name: minilm}]", "suite.corrections=[none,nnn]",
             "suite.lexical_weights=[0.0,0.3]")
    result = json.loads((out / "selection.json").read_text())
    assert result["agrees"], result  # conf/grounding/default.yaml is the development split's choice
    best = result["best"]
    hits, total = map(int, best["test top-1"].split("/"))
    assert total >= 90 and hits / total >= 0.9
    rows = {tuple(line.split(" | ")[:3]): line.split(" | ")[3].strip(" |")
            for line in (out / "table.md").read_text().splitlines() if line.startswith("| probe") or
            line.startswith("| integrated")}
    assert int(rows[("| probe held-out", "enriched + NNN", "minilm")].split("/")[0]) >= 8
    assert rows[("| integrated query test", "pipeline descriptions", "minilm")] == "9/9"
    absent = table_rows(out / "absent_cases.csv")
    named = [r for r in absent if r["kind"] == "named (vocabulary)"]
    assert named and all(r["absent"] == "True" and r["goal"] == "" for r in named)
    assert (out / "graph_minilm.json").exists() and "query_ms_median" in (out / "latency.md").read_text()


def test_source_correction_suite_on_a_small_study(tmp_path):
    out = tmp_path / "sc"
    run_eval("source_correction", out, "suite.study.inlets=[0.5,1.0]", "suite.study.spacing=1.5",
             f"suite.study_dir={tmp_path / 'studies'}", "suite.variants=[{physics: mean_field}]", "suite.workers=2",
             "suite.progress=false", "suite.study.averaging={duration: 90.0, spin_up: 30.0, sample_every: 1.0}",
             "suite.rooms=[study_cross_flow]", "suite.rooms_spacing=3.0", "suite.library_offset=0.75",
             "suite.sweep_passes=[2]", "suite.local_look.radius=0.4", "suite.local_look.dwell=1.0")
    counts = table_rows(out / "displaced.csv")
    assert {r["observed peak"] for r in counts} == {"sweep_smoothed", "sweep_raw", "field_smoothed", "field_raw",
                                                    "sweep_smoothed_2_passes", "sweep_raw_2_passes",
                                                    "sweep_smoothed_local_look", "sweep_raw_local_look"}
    n = int(counts[0]["configurations"])
    assert len(table_rows(out / "records_sweep_2_passes.csv")) == 2 * n
    looked = table_rows(out / "records_local_look.csv")
    assert len(looked) == 2 * n and all(int(r["look_stations"]) > 0 for r in looked)
    shown = {(r["observed peak"], r["inlet (m/s)"]): r["displaced"] for r in counts}
    for v in ("0.5", "1.0"):  # the look leaves the observed peak alone
        assert shown[("sweep_smoothed_local_look", v)] == shown[("sweep_smoothed", v)]
    records = table_rows(out / "records.csv")
    assert len(records) == 2 * n
    table = {r["method"]: r for r in table_rows(out / "correction_sweep_smoothed.csv")}
    n_eval = int(table["peak alone"]["calls"].split("/")[1])
    assert 0 < n_eval < len(records) and table["matching everywhere"]["calls"] == f"{n_eval}/{n_eval}"
    for r in table.values():
        assert float(r["all mean"]) >= 0 and int(r["improved"]) + int(r["degraded"]) <= n_eval
    assert table["map matching everywhere (dense library)"]["calls"] == f"{n_eval}/{n_eval}"
    assert float(table["oracle gate + map matching"]["non-displaced degraded"]) == 0
    rooms = table_rows(out / "rooms.csv")
    assert len(rooms) == 4 and all(0.0 <= float(r["Fisher p (one-sided)"]) <= 1.0 for r in rooms)
    physics = table_rows(out / "physics.csv")
    assert [r["physics"] for r in physics] == ["filament (gaden)", "mean_field"]
    from smelldiff.correction.model import CorrectionModel

    model = CorrectionModel.load(out / "correction_model.json")
    assert len(model.inlets) == n * 2 - n_eval and model.observed == "sweep_smoothed"
    assert (out / "correction_sweep_smoothed.png").exists() and "paper" in (out / "paper_vs_ours.md").read_text()


def table_rows(path):
    import csv

    return list(csv.DictReader(path.open()))


def test_diffusion_heldout_suite_on_a_tiny_split(tmp_path):
    from smelldiff.data.generate import generate

    data = tmp_path / "data"
    generate(data, n_layouts=6, seed=0, expert={"trajectories_per_layout": 20}, shard_size=3, workers=1,
             progress=False)
    out = tmp_path / "ho"
    heldout = (f"suite.data.out_dir={data}", "suite.data.val_fraction=0.34", "suite.requests=6", "suite.models=[v3]",
               "suite.best_of=3", "suite.guidance.segments_recurrent.recurrence=4")  # the row, at a test's cost
    run_eval("diffusion_heldout", out, *heldout)
    rows = {(r["proposal"], r["model"], r["guidance"]): r for r in table_rows(out / "table.csv")}
    expert, line = rows["expert (A*)", "-", "-"], rows["straight line", "-", "-"]
    assert float(expert["raw segment-valid rate"]) == 1.0 and expert["raw valid routes"] == "6/6"
    assert float(expert["raw length / expert (median)"]) == 1.0
    assert float(line["raw segment-valid rate"]) < 1.0
    for key in [("one proposal", "v3", g) for g in ("unguided", "paper", "segments", "segments_tight",
                                                     "segments_refined", "segments_recurrent")] + [
            ("one proposal, map withheld", "v3", "unguided"), ("best of 3", "v3", "segments_refined"),
            ("one proposal, DDIM-8", "v3", "segments_refined"), ("best of 3, DDPM-16", "v3", "segments_refined"),
            ("one proposal, DDPM-10", "v3", "segments_refined")]:
        assert rows[key]["deployed valid"] == "6/6", key  # repair always gives a valid route
    assert rows["best of 3", "v3", "segments_refined"]["any of N valid"].endswith("/6")
    cases = (out / "per_case.csv").read_text()
    assert "sample_ms" not in cases and (out / "timings.csv").exists()  # per-case results are timing-free
    run_eval("diffusion_heldout", tmp_path / "again", *heldout)
    assert (tmp_path / "again" / "per_case.csv").read_text() == cases  # same config and seed, same file


def test_planner_comparison_suite(tmp_path):
    out = tmp_path / "pc"
    run_eval("planner_comparison", out, "suite.pairs=3", "suite.models=[v3]", "suite.samples=3")
    rows = {r["planner"]: r for r in table_rows(out / "table.csv")}
    assert set(rows) == {"straight line", "A*", "gas A*", "guided diff. (v3), 1", "guided diff. (v3), best 3"}
    for name in ("A*", "gas A*", "guided diff. (v3), 1", "guided diff. (v3), best 3"):
        assert rows[name]["success"] == "3/3", name
    astar_len = float(rows["A*"]["length (m)"].split(" ")[0])
    assert float(rows["guided diff. (v3), 1"]["length (m)"].split(" ")[0]) >= astar_len - 1e-6
    assert "runtime_ms" not in (out / "per_case.csv").read_text()
    assert "| guided diff. (v3), 1 | 0.0313 |" in (out / "paper_vs_ours.md").read_text()  # the paper's v1 row beside


def test_guidance_ablation_suite(tmp_path):
    out = tmp_path / "ga"
    run_eval("guidance_ablation", out, "suite.seeds=2", "suite.models=[v3]", "suite.guidance.ours.recurrence=4")
    rows = table_rows(out / "table.csv")
    assert [(r["scene"], r["model"]) for r in rows] == [("scattered", "v3"), ("cluttered", "v3")]
    for r in rows:
        assert r["deployed valid, unguided"] == "2/2" and r["deployed valid, guided"] == "2/2"
        assert float(r["projected waypoints, guided"].split(" ")[0]) <= float(
            r["projected waypoints, unguided"].split(" ")[0])  # guidance moves waypoints out of obstacles
    assert "ours (guided)" in (out / "paper_vs_ours.md").read_text()


def test_guidance_dev_suite_pools_layouts(tmp_path):
    out = tmp_path / "gd"
    run_eval("guidance_dev", out, "suite.seeds=1", "suite.models=[v1]", "~suite.scenes.scattered",
             "suite.scenes.cluttered=[100,101]", "~suite.guidance.guided", "~suite.guidance.ours")
    (row,) = table_rows(out / "table.csv")
    assert row["scene"] == "cluttered" and row["deployed valid, refined"] == "2/2"
    cases = table_rows(out / "per_case.csv")
    assert [(c["layout"], c["guidance"], c["seed"]) for c in cases] == [
        ("100", "unguided", "7000"), ("101", "unguided", "7000"),
        ("100", "refined", "7000"), ("101", "refined", "7000")]


def test_dispersion_agreement_suite(tmp_path):
    out = tmp_path / "da"
    run_eval("dispersion_agreement", out, "suite.gases=[ethanol]", "suite.sources=[[2.0,2.55,0.5]]")
    (row,) = table_rows(out / "table.csv")
    assert row["gas"] == "ethanol"
    # the two models agree on where the plume is (committed run: 0.141 m apart, correlation 0.863)
    assert float(row["peak distance (m)"]) < 0.5 and float(row["profile correlation"]) > 0.6
    assert (out / "ethanol_filament_vs_mean_field.png").exists()


def test_results_index_lists_each_suite_with_its_paper_comparison(tmp_path):
    import shutil

    from smelldiff.eval.results_index import write_index

    shutil.copytree(ROOT / "results" / "guidance_ablation", tmp_path / "guidance_ablation")
    text = write_index(tmp_path).read_text()
    assert "## guidance_ablation: Table \"Guidance ablation\"" in text
    assert "[table.md](guidance_ablation/table.md)" in text and "### Guidance ablation: paper vs ours" in text
    assert "## execution" in text and "not run yet: `python eval.py suite=execution`" in text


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
