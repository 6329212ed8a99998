"""The mission's speed: missions from the sweep to the robot's arrival, with the room's flow cached.
Targets: <= 60 s for the whole mission on 2 cores, <= 10 s for the source inference (zones,
forward model from the room's flow, posterior per zone, the second look's inference included).

The missions are the missions suite's own (``conf/suite/missions.yaml``, its test split): the
first ``PER_FAMILY`` test missions of each room family, each run as deployed on a robot that has
the machine to itself (two threads for the forward model and the likelihood; the suite runs two
missions side by side on one thread each, so its per-mission times are several times slower).
Each mission also runs with the likelihood's rate searched at every step of its grid
(``source_term.rate_stride=1``, the search before the two-pass one) as the baseline, in the same
process; both must give the same goal. Each run factorises its own operators. The text encoder is
loaded once before the runs (a deployed robot keeps it loaded)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from benchmarks.common import write
from smelldiff.eval.missions import draw_mission, mission_for, split_of
from smelldiff.eval.runner import compose_suite
from smelldiff.eval.tables import markdown_table
from smelldiff.mapping.source_term import forget_forward_solvers

PER_FAMILY = 3
THREADS = 2
TARGETS = {"total (s)": 60.0, "inference (s)": 10.0}


def missions(suite) -> list[dict]:
    """The first :data:`PER_FAMILY` test-split missions of each of ``suite``'s room families."""
    picked, per = [], {}
    for k in range(suite.count):
        family = suite.families[k % len(suite.families)]["name"]
        if split_of(k, suite.dev_percent) != "test" or per.get(family, 0) >= PER_FAMILY:
            continue
        per[family] = per.get(family, 0) + 1
        picked.append(draw_mission(k, suite.families, tuple(suite.speeds), list(suite.gases), suite.leak_spacing,
                                   suite.spawn_distance, suite.seed))
    return picked


def run(mission, drawn: dict, **term):
    """One run of ``drawn`` with ``term`` over the mission's source-term settings."""
    forget_forward_solvers()
    return replace(mission, source_term=dict(mission.source_term) | term).run(drawn["leaks"], drawn["request"],
                                                                            execute=True)


def main() -> None:
    suite = compose_suite("missions", [f"suite.mission.localise.threads={THREADS}"])
    suite.mission.grounder()  # the encoder, loaded once
    rows = []
    for drawn in missions(suite):
        mission = mission_for(drawn, suite.mission)  # solves the room's flow: cached before the timed runs
        baseline = run(mission, drawn, rate_stride=1)
        result = run(mission, drawn)
        truth = result.truth()
        inference = result.times.get("inference", 0.0)
        before = baseline.times.get("inference", 0.0)
        same = (result.goal is None) == (baseline.goal is None) and (
            result.goal is None or np.array_equal(result.goal, baseline.goal))
        rows.append({"mission": drawn["k"], "family": drawn["family"], "inlet (m/s)": drawn["speed"],
                     "leaks": len(drawn["leaks"]), "gas": drawn["leaks"][0]["gas"],
                     "total (s)": round(sum(result.times.values()), 1), "inference (s)": round(inference, 1),
                     "inference, every rate step (s)": round(before, 1),
                     "speed-up": round(before / max(inference, 1e-9), 2), "same goal": same,
                     **{f"{k} (s)": round(v, 2) for k, v in result.times.items() if k != "inference"},
                     "looks": result.looks,
                     "arrival (m)": None if truth is None or result.execution is None
                     else round(float(np.linalg.norm(result.execution.final_pose[:2] - truth)), 3)})
        print(rows[-1], flush=True)
    summary = []
    for label, sel in (("all", rows), *((f, [r for r in rows if r["family"] == f])
                                        for f in dict.fromkeys(r["family"] for r in rows))):
        summary.append({"missions": label, "n": len(sel),
                        **{f"{q} median": float(np.median([r[q] for r in sel])) for q in TARGETS},
                        **{f"{q} max": max(r[q] for r in sel) for q in TARGETS},
                        **{f"within {t:g} s ({q.split(' ')[0]})": sum(r[q] <= t for r in sel)
                           for q, t in TARGETS.items()},
                        "inference speed-up median": float(np.median([r["speed-up"] for r in sel])),
                        "same goals": sum(r["same goal"] for r in sel)})
    columns = list(dict.fromkeys(k for r in rows for k in r))
    text = ("# Mission benchmark (one process; the room's flow cached, the encoder loaded)\n\n"
            f"The first {PER_FAMILY} test-split missions of each room family of the missions suite, each run "
            f"as deployed with {THREADS} threads, and again with the likelihood's rate searched at every grid "
            f"step (the baseline, rate_stride=1) in the same process. Targets: a mission <= "
            f"{TARGETS['total (s)']:g} s, its source inference <= {TARGETS['inference (s)']:g} s.\n\n"
            + markdown_table(summary, list(summary[0]), 1) + "\n\n## Per mission\n\n"
            + markdown_table(rows, columns))
    write("mission", {"summary": summary, "missions": rows}, text, threads=THREADS)


if __name__ == "__main__":
    main()
