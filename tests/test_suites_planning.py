"""The diffusion and planner suites end to end on tiny settings."""

from suite_runs import run_eval, table_rows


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
