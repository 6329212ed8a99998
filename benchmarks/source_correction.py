"""Source correction end to end on the reference room, from nothing: the flow solves (empty cache),
the study of every configuration on 2 worker processes, and the analysis with its tables and
figures (the paper's protocol); then the dense map library (a second study on the shifted lattice)
and the analysis with whole-map matching; then the study whose robot takes a second look
(``suite.local_look``) and the analysis with its tables, which give our best gate. Target: the
paper's protocol <= 15 min on 2 cores; the best gate's own chain (flows, second-look study,
library, analysis) is reported beside it. The repeated-sweep studies (``suite.sweep_passes``) are
not part of either chain and not timed here."""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from benchmarks.common import measure_table, write

WORKERS = 2
TARGET_S = 15 * 60
TARGETED = ("paper", "best gate")  # the chains the 15 min target applies to


def main() -> None:
    from smelldiff.eval.correction.study import generate_study, source_positions, study_folder
    from smelldiff.eval.runner import compose_suite
    from smelldiff.flow.backends import BuiltinFlow
    from smelldiff.world.room import load_room

    tmp = Path(tempfile.mkdtemp(prefix="smelldiff-correction-"))
    old_cache = os.environ.get("SMELLDIFF_CACHE")
    os.environ["SMELLDIFF_CACHE"] = str(tmp / "cache")  # the flow solves count, as on a fresh machine
    try:
        # the reference room alone (no physics variants, no additional rooms), the library added later
        suite = compose_suite("source_correction", [f"suite.study_dir={tmp / 'studies'}", f"suite.workers={WORKERS}",
                                                    "suite.progress=false", "suite.variants=[]", "suite.rooms=[]"])
        offset = suite.library_offset  # the suite's dense library
        look = dict(suite.local_look)  # the suite's second look
        cfg = replace(suite.study, maps=True)
        suite = replace(suite, study=cfg, library_offset=None, sweep_passes=[], local_look=None)
        room = load_room(cfg.world)
        t0 = time.perf_counter()
        for v in cfg.inlets:
            BuiltinFlow(speed=v).solve(room)
        flow_s = time.perf_counter() - t0
        studies = tmp / "studies"
        t0 = time.perf_counter()
        records = generate_study(cfg, study_folder(studies, cfg), WORKERS, progress=False)
        study_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        suite.run(tmp / "out")
        analysis_s = time.perf_counter() - t0
        lib_cfg = replace(cfg, lattice_offset=offset)
        t0 = time.perf_counter()
        library = generate_study(lib_cfg, study_folder(studies, lib_cfg), WORKERS, progress=False)
        library_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        replace(suite, library_offset=offset).run(tmp / "out_maps")
        map_analysis_s = time.perf_counter() - t0
        look_cfg = replace(cfg, local_look=look)
        t0 = time.perf_counter()
        generate_study(look_cfg, study_folder(studies, look_cfg), WORKERS, progress=False)
        look_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        replace(suite, library_offset=offset, local_look=look).run(tmp / "out_look")
        look_analysis_s = time.perf_counter() - t0
    finally:
        if old_cache is None:
            os.environ.pop("SMELLDIFF_CACHE", None)
        else:
            os.environ["SMELLDIFF_CACHE"] = old_cache
        shutil.rmtree(tmp, ignore_errors=True)
    protocol = flow_s + study_s + analysis_s
    per_config = study_s * WORKERS / len(records)
    rows = [{"stage": "flow solves (built-in, 3 inlets)", "s": flow_s},
            {"stage": f"study ({len(records)} configurations, {WORKERS} workers)", "s": study_s},
            {"stage": "analysis, tables, figures", "s": analysis_s},
            {"stage": "paper protocol, end to end", "s": protocol},
            {"stage": f"dense map library ({len(library)} configurations, {WORKERS} workers)", "s": library_s},
            {"stage": "analysis with whole-map matching", "s": map_analysis_s},
            {"stage": "with whole-map matching, end to end", "s": protocol + library_s + map_analysis_s},
            {"stage": f"study with the second look ({len(records)} configurations, {WORKERS} workers)", "s": look_s},
            {"stage": "analysis with whole-map matching and the second-look tables", "s": look_analysis_s},
            {"stage": "best gate (second look, map matching), end to end: flows, second-look study, library, "
                      "analysis", "s": flow_s + look_s + library_s + look_analysis_s}]
    text = measure_table(
        f"Source correction benchmark: {cfg.world}, {len(source_positions(cfg))} positions x {len(cfg.inlets)} "
        f"inlets, from an empty study folder and flow cache", [
            *((r["stage"], f"{r['s']:.1f} s", f"<= {TARGET_S} s" if r["stage"].startswith(TARGETED) else "-")
              for r in rows),
            ("simulation per configuration (one core)", f"{per_config:.2f} s", "-")])
    write("source_correction", rows, text, threads=f"{WORKERS} worker processes")
