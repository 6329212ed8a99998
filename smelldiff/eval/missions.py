"""``missions`` (ours; the paper's Table "Matched Gazebo execution results", widened): randomised
missions over several room families, each a robot sent to a named leak, judged by its arrival.

Mission k is drawn from ``numpy.random.default_rng([seed, k])``: a room family (in turn), for a
procedural family a layout of the data generator given a west inlet and an east outlet, an inlet
speed on a 0.05 m/s lattice in [``speeds``] (the lattice lets flows be cached), 1 to 3 leaks of
catalogue gases drawn with replacement (two may be the same gas) at random free positions the
robot can stand on, at least ``leak_spacing`` m apart, the first of them (the requested one) at
least ``spawn_distance`` m from the spawn, at heights in [0.3, 0.7] m, and one request for the
first leak's gas drawn from the language test split. The split of the missions: development when
crc32(k) % 100 < ``dev_percent`` (settings are chosen there), test otherwise (reported).

Per mission the deployed mission (conf/mission/) runs once as configured ("ours": source-term
estimation, second look) and once with the sweep's smoothed peak and no second look (the
estimate the pipeline had before); the oracle goal is the true leak. Each goal is planned with
every planner and the route followed in MuJoCo. Success: the right gas, arrival within
``success_radius`` m of a true leak of that gas and no collision. The filament step is the
largest of 0.1, 0.05, 0.025 s that keeps a filament within one cell per step in that flow.
"""

from __future__ import annotations

import zlib
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from smelldiff.eval.error_figures import plot_error_cdfs
from smelldiff.eval.tables import markdown_table, write_csv, write_table

DT_CHOICES = (0.1, 0.05, 0.025)  # s; 1 / sample rate (0.5 s) is a whole number of each


def split_of(k: int, dev_percent: int) -> str:
    return "development" if zlib.crc32(f"mission {k}".encode()) % 100 < dev_percent else "test"


def _family_room(family: dict, k: int, rng: np.random.Generator):
    from smelldiff.world.layouts import procedural_room
    from smelldiff.world.room import load_room, room_from_dict

    if "world" in family:
        return load_room(family["world"])
    base = procedural_room(family["procedural"], rng, name=f"procedural_{k}")
    a = float(rng.uniform(0.5, 2.5))
    b = float(rng.uniform(0.5, 2.5))
    data = base.to_dict() | {"inlets": [{"wall": "west", "span": [a, a + 2.0], "z": [0.0, 3.0]}],
                             "outlets": [{"wall": "east", "span": [b, b + 2.0], "z": [0.0, 3.0]}]}
    return room_from_dict(data, f"procedural mission layout {k}")


def draw_mission(k: int, families: list[dict], speeds: tuple[float, float], gases: list[str],
                 leak_spacing: float, spawn_distance: float, seed: int) -> dict:
    """Mission ``k``: its room, family, inlet speed, spawn, leaks and request (see the module docstring)."""
    from smelldiff.graph.request_set import requests
    from smelldiff.world.occupancy import PlanningMaps

    rng = np.random.default_rng([seed, k])
    family = families[k % len(families)]
    for _ in range(20):  # a procedural layout whose openings no free cell reaches is drawn again
        room = _family_room(family, k, rng)
        try:
            from smelldiff.flow.room_flow import room_domain

            room_domain(room, 0.5)
            break
        except ValueError:
            continue
    maps = PlanningMaps(room)
    free = maps.grid.centre_of(np.argwhere(~maps.inflated))
    spawn = free[np.argmin(np.linalg.norm(free - np.asarray(room.spawn[:2]), axis=1))]
    lattice = np.round(np.arange(speeds[0], speeds[1] + 1e-9, 0.05), 2)
    speed = float(rng.choice(lattice))
    n = int(rng.integers(1, 4))
    leaks: list[dict] = []
    while len(leaks) < n:
        p = free[rng.integers(len(free))]
        if not leaks and np.linalg.norm(p - spawn) < spawn_distance:
            continue
        if any(np.linalg.norm(p - np.asarray(q["position"][:2])) < leak_spacing for q in leaks):
            continue
        leaks.append({"gas": str(rng.choice(gases)), "position": [float(p[0]), float(p[1]),
                                                                   float(np.round(rng.uniform(0.3, 0.7), 2))]})
    pool = [r.query for r in requests("test") if r.gas == leaks[0]["gas"]]
    return {"k": k, "family": family["name"], "room": replace(room, spawn=np.array([*spawn, 0.0])),
            "flow": family["flow"], "speed": speed, "leaks": leaks, "request": str(rng.choice(pool)),
            "sweep_speed": family.get("sweep_speed"), "lid": family.get("lid", "default")}


def _flow(name: str, speed: float):
    from smelldiff.config_files import build_entry

    return build_entry("flow", name, {"speed": speed})


def mission_for(drawn: dict, base):
    """The deployed mission ``base`` set up for mission ``drawn`` (:func:`draw_mission`): its room
    and flow (solved here, so cached for the run), the filament time step that keeps the fastest
    wind within a cell a step, its family's lid and sweep speed."""
    room = drawn["room"]
    flow = _flow(drawn["flow"], drawn["speed"])
    field = flow.solve(room)
    top = float(np.linalg.norm(field.velocity, axis=-1).max())
    dt = next((d for d in DT_CHOICES if d * top <= room.resolution), DT_CHOICES[-1])
    term = dict(base.source_term) | ({} if drawn["lid"] == "default" else {"lid": drawn["lid"]})
    sweep = dict(base.sweep) | ({} if drawn["sweep_speed"] is None else {"speed": drawn["sweep_speed"]})
    return replace(base, world=room, flow=flow, filament=replace(base.filament, dt=dt), source_term=term, sweep=sweep)


_STATE: dict = {}


def _init(mission, planners):
    """A worker's state. One torch thread per worker (the workers share the cores): a worker forked
    from a parent whose OpenMP pool had started hangs in its first multi-threaded torch call."""
    import torch

    torch.set_num_threads(1)
    _STATE.update(mission=mission, planners=planners)


def _run_one(job: tuple) -> list[dict]:
    """Every row (goal x planner) of one mission; a mission that raises is a failed row per goal and
    planner with the error, so one bad draw does not stop the suite."""
    try:
        return _mission_rows(job)
    except Exception as err:  # recorded and counted as a failure, never silently dropped
        drawn, split, _ = job
        return [{"mission": drawn["k"], "split": split, "family": drawn["family"], "world": drawn["room"].name,
                 "speed": drawn["speed"], "leaks": len(drawn["leaks"]), "gas": drawn["leaks"][0]["gas"],
                 "request": drawn["request"], "goal": goal, "planner": name, "correct_gas": False,
                 "looked_twice": False, "status": f"error: {type(err).__name__}: {err}", "success": False}
                for goal in ("smoothed peak", "ours", "oracle") for name in _STATE["planners"]]


def _mission_rows(job: tuple) -> list[dict]:
    """Every row (goal x planner) of one mission."""
    from smelldiff.execution.follower import FollowerConfig, execute_route
    from smelldiff.world.occupancy import PlanningMaps

    drawn, split, success_radius = job
    base, planners = _STATE["mission"], _STATE["planners"]
    room = drawn["room"]
    ours_m = mission_for(drawn, base)
    dt = ours_m.filament.dt
    peak_m = replace(ours_m, localise=dict(base.localise) | {"estimator": "smoothed_peak"}, second_look=None)
    common = {"mission": drawn["k"], "split": split, "family": drawn["family"], "world": room.name,
              "speed": drawn["speed"], "leaks": len(drawn["leaks"]), "gas": drawn["leaks"][0]["gas"],
              "request": drawn["request"], "dt": dt}
    results = {"ours": ours_m.run(drawn["leaks"], drawn["request"], execute=False, route=False),
               "smoothed peak": peak_m.run(drawn["leaks"], drawn["request"], execute=False, route=False)}
    truths = [np.asarray(q["position"][:2]) for q in drawn["leaks"] if q["gas"] == common["gas"]]
    maps = PlanningMaps(room)
    config = FollowerConfig(**(base.follower or {}))  # the deployed follower
    goals = {label: (r.goal, r.answer["gas"] == common["gas"], r) for label, r in results.items()}
    goals["oracle"] = (np.asarray(drawn["leaks"][0]["position"][:2]), True, None)
    rows = []
    for label, (goal, correct, result) in goals.items():
        times = {} if result is None else {f"{k}_s": round(v, 3) for k, v in result.times.items()}
        info = {"grounded": common["gas"] if result is None else result.answer["gas"], "correct_gas": correct,
                "looked_twice": bool(result is not None and result.looked),
                "looks": 0 if result is None else result.looks}
        if goal is None:
            rows += [common | info | {"goal": label, "planner": name, "status": "no goal", "success": False}
                     | times for name in planners]
            continue
        source = float(min(np.linalg.norm(goal - t) for t in truths))
        field_ = (results["ours"].sweeps[common["gas"]].mean if common["gas"] in results["ours"].sweeps
                  else np.zeros(maps.grid.shape))
        for name, planner in planners.items():
            plan = planner.plan(maps, room.spawn[:2], goal, field_ / max(float(field_.max()), 1e-12))
            row = common | info | {"goal": label, "planner": name, "source_error_m": source} | times
            if not plan.success:
                rows.append(row | {"status": f"no route: {plan.reason}", "success": False})
                continue
            rec = execute_route(room, plan.path, np.asarray(room.spawn, dtype=float), config)
            arrival = float(min(np.linalg.norm(rec.final_pose[:2] - t) for t in truths))
            rows.append(row | {"status": rec.status, "projection_m": float(np.linalg.norm(plan.path[-1] - goal)),
                               "arrival_m": arrival, "collided": rec.collided, "route_length_m": plan.metrics.length,
                               "success": bool(correct and arrival <= success_radius and not rec.collided)})
    return rows


def _summary(sel: list[dict]) -> dict:
    """One table row over missions ``sel``; a mission with no goal or no route counts as never
    arriving (an infinite error)."""
    arr = np.array([r.get("arrival_m", np.inf) for r in sel], dtype=float)
    src = np.array([r.get("source_error_m", np.inf) for r in sel], dtype=float)
    return {"n": len(sel), "success %": 100.0 * np.mean([r["success"] for r in sel]),
            "right gas %": 100.0 * np.mean([r["correct_gas"] for r in sel]),
            "source median (m)": float(np.percentile(src, 50, method="higher")),
            "arrival median (m)": float(np.percentile(arr, 50, method="higher")),
            "arrival P90 (m)": float(np.percentile(arr, 90, method="higher")),
            "collisions": int(sum(bool(r.get("collided")) for r in sel)),
            "looked twice": int(sum(r["looked_twice"] for r in sel))}


PAPER = {"A*": 0.39, "diffusion": 0.31}  # m, the execution table's mean arrival over its three runs per planner
TARGET = {"success %": 90.0, "arrival median (m)": 0.30, "arrival P90 (m)": 0.60}


@dataclass
class MissionsSuite:
    mission: object  # the deployed Mission (conf/mission/)
    planners: dict  # label -> planner (conf/planner/)
    families: list  # [{name, world | procedural, flow, sweep_speed?, lid?}]
    count: int  # missions drawn (both splits)
    dev_percent: int
    splits: list  # which splits to run
    speeds: list  # [low, high] m/s
    gases: list
    leak_spacing: float  # m
    spawn_distance: float  # m
    success_radius: float  # m
    workers: int
    progress: bool
    seed: int

    def run(self, out_dir) -> dict:
        from tqdm import tqdm

        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        planners = {p.name: p for p in self.planners.values()}
        jobs = []
        for k in range(self.count):
            split = split_of(k, self.dev_percent)
            if split in self.splits:
                jobs.append((draw_mission(k, self.families, tuple(self.speeds), list(self.gases), self.leak_spacing,
                                          self.spawn_distance, self.seed), split, self.success_radius))
        rows: list[dict] = []
        bar = tqdm(total=len(jobs), desc="missions", disable=not self.progress)
        with ProcessPoolExecutor(max(1, self.workers), initializer=_init,
                                 initargs=(self.mission, planners)) as pool:
            for got in pool.map(_run_one, jobs):
                rows += got
                bar.update()
        bar.close()
        write_csv(out_dir / "per_case.csv", rows)
        table = []
        for split in self.splits:
            for subset, keep in (("all", lambda r: True), ("right gas", lambda r: r["correct_gas"])):
                for goal in ("smoothed peak", "ours", "oracle"):
                    for name in planners:
                        sel = [r for r in rows if r["split"] == split and r["goal"] == goal and r["planner"] == name
                               and keep(r)]
                        if sel:
                            table.append({"split": split, "missions": subset, "goal": goal, "planner": name}
                                         | _summary(sel))
        columns = list(table[0]) if table else ["split"]
        write_table(out_dir, table, columns, f"Missions: {len(jobs)} drawn over {len(self.families)} room "
                    f"families; success = right gas, arrival within {self.success_radius} m, no collision",
                    "tab:missions", digits=2)
        compared = [{"quantity": q, "paper": f"{PAPER[t['planner']]:.2f} (mean of 3 hand-placed runs)"
                     if q == "arrival median (m)" else "-", "target": TARGET[q], "ours": t[q],
                     "smoothed peak": next(u[q] for u in table if u["goal"] == "smoothed peak"
                                           and u["planner"] == t["planner"] and u["split"] == t["split"]
                                           and u["missions"] == "all"), "planner": t["planner"], "split": t["split"]}
                    for t in table if t["goal"] == "ours" and t["missions"] == "all" for q in TARGET]
        (out_dir / "paper_vs_ours.md").write_text(
            "# Missions against the targets (the paper ran three hand-placed missions per planner)\n\n"
            + markdown_table(compared, ["split", "planner", "quantity", "target", "ours", "smoothed peak", "paper"], 2))
        ours = [r for r in rows if r["goal"] == "ours"]
        timing = {k: float(np.median([r[k] for r in ours if k in r])) for k in sorted({k for r in ours for k in r
                                                                                          if k.endswith("_s")})}
        (out_dir / "timings.md").write_text("Median seconds per stage of the deployed mission\n\n"
                                            + markdown_table([timing], list(timing)))
        plot_error_cdfs(out_dir / "arrival_cdf.png", {
            f"{goal}, {name}": [r["arrival_m"] for r in rows if r["goal"] == goal and r["planner"] == name
                                and "arrival_m" in r]
            for goal in ("smoothed peak", "ours", "oracle") for name in planners},
            "arrival error to the true leak (m)", "share of missions", 3.0, mark_style=":", styles=("-", "--"),
            figsize=(6, 4), legend_size=7)
        return {"missions": len(jobs)}
