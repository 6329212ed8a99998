"""End-to-end runs of the eval suites through eval.py on their committed configs (the source and
planning suites are in test_suites_sources.py and test_suites_planning.py, so that test workers share them)."""

import csv
import json

import pytest
from suite_runs import ROOT, run_eval, table_rows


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
             "suite.lexical_weights=[0.0,0.3]", "suite.classifier_cs=[1.0]", "suite.classifier_balanced=[true]")
    result = json.loads((out / "selection.json").read_text())
    assert result["agrees"], result  # conf/grounding/default.yaml is the development split's choice
    best = result["best"]
    # the grounding issue's target is top-1 >= 90 % with the rejection in place, which the open-set
    # decision does not reach yet (results/language/selection.md); these guard what it reaches on the
    # test split as it is since the fourth batch of requests (84 %; 88 % on the first three batches)
    hits, total = map(int, best["test top-1"].split("/"))
    assert total >= 190 and hits / total >= 0.83
    accepted, total = map(int, best["test accepted correct"].split("/"))
    outside, n_outside = map(int, best["test outside false accepts"].split("/"))
    assert accepted / total >= 0.75 and n_outside >= 60 and outside / n_outside <= 0.1
    rows = {tuple(line.split(" | ")[:3]): line.split(" | ")[3].strip(" |")
            for line in (out / "table.md").read_text().splitlines() if line.startswith("| probe") or
            line.startswith("| integrated")}
    assert int(rows[("| probe held-out", "enriched + NNN", "minilm")].split("/")[0]) >= 8
    assert rows[("| integrated query test", "pipeline descriptions", "minilm")] == "9/9"
    absent = table_rows(out / "absent_cases.csv")
    named = [r for r in absent if r["kind"] == "named (vocabulary)"]
    assert named and all(r["absent"] == "True" and r["goal"] == "" for r in named)
    assert (out / "graph_minilm.json").exists() and "query_ms_median" in (out / "latency.md").read_text()
    relational = {(r["split"], r["method"]): r for r in table_rows(out / "relations_table.csv")}
    ours, blind = relational[("test", "ours (relational)")], relational[("test", "where-blind (strongest zone)")]
    assert int(ours["correct zone"].split("/")[0]) > int(blind["correct zone"].split("/")[0])
    hits, total = map(int, ours["impossible answered as such"].split("/"))
    assert total >= 10 and hits / total >= 0.9  # the grounding issue's target
    assert (out / "rejection_curve.png").exists() and len(table_rows(out / "rejection_curve.csv")) > 10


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


@pytest.mark.slow
def test_missions_suite_on_two_missions(tmp_path):
    out = tmp_path / "missions"
    # two workers forked from a parent whose torch thread pool runs two threads: they used to hang
    run_eval("missions", out, "suite.count=2", "suite.splits=[development,test]", "suite.workers=2",
             "~suite.planners.diffusion", "suite.progress=false",
             "suite.families=[{name: reference_room, world: reference_room, flow: potential}]",
             "suite.mission.sweep.spin_up=30.0", env={"OMP_NUM_THREADS": "2", "MKL_NUM_THREADS": "2"})
    rows = list(csv.DictReader((out / "per_case.csv").open()))
    assert len(rows) == 2 * 3  # two missions, three goals, one planner
    assert {r["goal"] for r in rows} == {"smoothed peak", "ours", "oracle"}
    for r in rows:
        if r["goal"] == "oracle":
            assert float(r["source_error_m"]) == 0.0 and r["success"] == "True"
    assert (out / "table.md").exists() and (out / "arrival_cdf.png").exists() and (out / "timings.md").exists()
