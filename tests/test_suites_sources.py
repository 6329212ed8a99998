"""The source-correction and source-inference suites end to end on small studies."""

import csv

import pytest
from suite_runs import run_eval, table_rows


@pytest.mark.slow  # three minutes even on its small study: make test-all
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


@pytest.mark.slow  # a minute of single-worker study and calibration: make test-all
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
