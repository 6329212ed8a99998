"""Suites for the diffusion planner.

``planner_comparison`` (paper Table "Controlled planner comparison"): 12 free start-goal pairs >= 3 m
apart (NumPy seed 0) on planning_map with one common concentration field; A*, gas-guided A*, one
guided v1 proposal (the first of the ten draws) and best-of-ten; metrics on the deployed routes,
raw validity counted, runtime with one torch thread after a warm-up (best-of-ten both batched and
as ten sequential loops).

``guidance_ablation`` (paper Table "Guidance ablation"): a scattered and a cluttered layout, fixed
endpoints, both models, scales 0 and 5, ten paired seeds; original segments needing repair (of
31, after projection, by the deployed half-cell grid line-of-sight test and by the continuous
checker) and projected waypoints.

``diffusion_heldout`` lives in :mod:`smelldiff.eval.diffusion_heldout`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np

from smelldiff.diffusion.guidance import Guidance
from smelldiff.dispersion.domain import FREE, OUTLET
from smelldiff.dispersion.mean_field import MeanFieldSolver
from smelldiff.eval.tables import markdown_table, mean_sd, write_csv, write_table
from smelldiff.planning.astar import AStarPlanner
from smelldiff.planning.diffusion import DiffusionPlanner
from smelldiff.planning.metrics import PathEvaluator
from smelldiff.planning.requests import free_pairs
from smelldiff.world.layouts import procedural_room
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.paths import path_length
from smelldiff.world.room import load_room

PAPER_PLANNER = {"A*": (0.0302, 0.442, 5.76, 15.2), "gas A*": (0.0455, 0.446, 5.78, 72.3),
                 "guided diff., 1": (0.0313, 0.589, 8.00, 41.7), "guided diff., best 10": (0.0476, 0.547, 9.71, 407.7)}
PAPER_GUIDANCE = {("scattered", "v1"): (8.39, 3.23), ("scattered", "v3"): (7.10, 4.19),
                  ("cluttered", "v1"): (27.74, 7.42), ("cluttered", "v3"): (24.84, 5.81)}


pm = partial(mean_sd, mean=".4g", sd=".3g")  # this suite's digits: 4 significant, the s.d. 3


def common_field(maps: PlanningMaps, source, wind, diffusivity: float) -> np.ndarray:
    """Steady 2-D mean-field concentration from one source in uniform wind, the walls acting as open
    boundaries (the planning arenas have uniform wind and no wakes); ``diffusivity`` (m^2/s) is a
    room-scale turbulent mixing coefficient, so the plume spans the map."""
    kind = np.where(maps.occupancy, 1, FREE).astype(np.int8)
    kind[0, :] = kind[-1, :] = kind[:, 0] = kind[:, -1] = OUTLET
    velocity = np.zeros(maps.grid.shape + (2,))
    velocity[kind == FREE] = np.asarray(wind, dtype=float)
    solver = MeanFieldSolver(maps.grid, kind, velocity, diffusivity)
    return np.maximum(solver.solve(np.asarray(source, dtype=float)[:2], 1.0), 0.0)


@dataclass
class PlannerComparisonSuite:
    """Rows: the straight line (raw, the trivial baseline), A*, gas A*, and per model in ``models``
    one guided proposal (the first draw) and best-of-N, deployed. ``diffusion`` builds the planner as
    deployed (``conf/planner/diffusion.yaml``, composed as a partial: guidance, sampler, margin);
    each model row is it with that model, ``samples`` and the suite's seed. Timings go to
    ``timings.csv``."""

    world: str
    pairs: int
    min_distance: float
    pair_seed: int
    source: list
    wind: list
    diffusivity: float
    models: list
    samples: int
    diffusion: Callable[..., DiffusionPlanner]  # conf/planner/diffusion.yaml, partial (no release loaded twice)
    astar: AStarPlanner  # ... and conf/planner/astar.yaml
    gas_astar: AStarPlanner  # ... and conf/planner/gas_astar.yaml
    seed: int

    def run(self, out_dir):
        out_dir = Path(out_dir)
        room = load_room(self.world)
        maps = PlanningMaps(room)
        ppm = common_field(maps, self.source, self.wind, self.diffusivity)
        c = np.clip(ppm / ppm.max(), 0, 1)
        evaluator = PathEvaluator(maps, c)
        astar, gas = self.astar, self.gas_astar
        diffs = {m: self.diffusion(model=m, samples=self.samples, seed=self.seed, threads=1) for m in self.models}
        AStarPlanner.warm_up()
        for diff in diffs.values():
            diff.warm_up()
        cases = []
        paper_row = {"A*": "A*", "gas A*": "gas A*"}  # our row label -> the paper's row (PAPER_PLANNER)
        pairs = free_pairs(maps, self.pairs, self.min_distance, self.pair_seed)
        for i, (a, b) in enumerate(pairs):
            line = np.linspace(a, b, 32)
            m = evaluator(line)
            cases.append(self._row(i, "straight line", m.valid, m, 0.0, m.valid))
            for planner in (astar, gas):
                r = planner.plan(maps, a, b, c)
                cases.append(self._row(i, planner.name, r.success, r.metrics, r.runtime_ms, None))
            for model, diff in diffs.items():
                proposals, ms_batched = diff.propose(maps, a, b, c, seed=self.seed + i)
                # the sequential ten-loop of the paper: the same N draws one batch of 1 at a time
                t0 = time.perf_counter()
                for k in range(self.samples):
                    diff.propose(maps, a, b, c, samples=1, seed=self.seed + 1000 * i + k)
                ms_sequential = (time.perf_counter() - t0) * 1e3
                _, ms_one = diff.propose(maps, a, b, c, samples=1, seed=self.seed + i)
                best, sel = diff.select(proposals, maps, evaluator)
                for label, k, ms, paper in ((f"guided diff. ({model}), 1", 0, ms_one, "guided diff., 1"),
                                            (f"guided diff. ({model}), best {self.samples}", best, ms_batched,
                                             f"guided diff., best {self.samples}")):
                    paper_row[label] = paper
                    route, report, _ = diff.deploy(maps, proposals[k])
                    info = {"projected": report.projected, "repaired": report.invalid_continuous,
                            "raw_length": float(path_length(proposals[k]))}
                    m = evaluator(route) if route is not None else None
                    cases.append(self._row(i, label, m is not None and m.valid, m, ms,
                                           sel["raw_invalid_segments"][k] == 0, sequential_ms=ms_sequential
                                           if label.endswith(f"best {self.samples}") else None, **info))
        rows = []
        for label in dict.fromkeys(r["planner"] for r in cases):
            sel = [r for r in cases if r["planner"] == label]
            ok = [r for r in sel if r["success"]]
            row = {"planner": label, "success": f"{len(ok)}/{len(sel)}",
                   "exposure": pm([r["exposure"] for r in ok]), "clearance (m)": pm([r["clearance"] for r in ok]),
                   "length (m)": pm([r["length"] for r in ok]),
                   "runtime (ms)": "-" if label == "straight line" else pm([r["runtime_ms"] for r in sel])}
            if label.startswith("guided") or label == "straight line":
                row["raw segment-valid"] = f"{sum(bool(r['raw_valid']) for r in sel)}/{len(sel)}"
            if label.startswith("guided"):
                row["raw length (m)"] = pm([r["raw_length"] for r in sel])
            if label.endswith(f"best {self.samples}"):
                row["best-10 sequential (ms)"] = pm([r["sequential_ms"] for r in sel])
            rows.append(row)
        cols = ["planner", "success", "exposure", "clearance (m)", "length (m)", "runtime (ms)", "raw segment-valid",
                "raw length (m)", "best-10 sequential (ms)"]
        deployed = next(iter(diffs.values()))  # every model row shares its settings
        g = deployed.guidance
        write_table(out_dir, rows, cols, f"Controlled planner comparison on {room.name} (mean ± s.d. over successes; "
                    f"diffusion {deployed.sampler}, guidance scale {g.scale:g}"
                    f"{', segment-aware' if g.segment_points else ''}, deployed routes with a "
                    f"{deployed.margin:g} m margin; the straight line raw; 1 torch thread).", "tab:planner")
        write_csv(out_dir / "per_case.csv", [{k: v for k, v in r.items() if not k.endswith("_ms")} for r in cases])
        write_csv(out_dir / "timings.csv", [{"pair": r["pair"], "planner": r["planner"], "runtime_ms": r["runtime_ms"],
                                             "sequential_ms": r.get("sequential_ms")} for r in cases])
        paper_cols = ["paper exposure", "paper clearance (m)", "paper length (m)", "paper runtime (ms)"]

        compared = [{"planner": r["planner"],
                     **dict(zip(paper_cols, map(str, PAPER_PLANNER.get(paper_row.get(r["planner"]), ("-",) * 4)),
                                strict=True)),
                     "ours": f"exposure {r['exposure']}, clearance {r['clearance (m)']}, length {r['length (m)']}, "
                             f"runtime {r['runtime (ms)']}"} for r in rows]
        (out_dir / "paper_vs_ours.md").write_text(
            "# Planner comparison: paper vs ours\n\n" + markdown_table(compared, ["planner", *paper_cols, "ours"])
            + "\nOur map, field and pairs are this suite's config (the paper's map is not published). The paper's "
              "diffusion rows are v1.\n")
        return {"rows": rows}

    @staticmethod
    def _row(i, planner, success, m, ms, raw_valid, **extra):
        return {"pair": i, "planner": planner, "success": bool(success), "exposure": m.exposure if m else None,
                "clearance": m.clearance if m else None, "length": m.length if m else None, "runtime_ms": ms,
                "raw_valid": raw_valid, **extra}


def repair_stats(diff: DiffusionPlanner, maps: PlanningMaps, start, goal, seed: int | None = None,
                 concentration: np.ndarray | None = None) -> dict:
    """Deployed repair workload of one unselected proposal (the first draw of ``seed``, the
    planner's own seed when None), with the sampling time in ms as ``sample_ms``."""
    r = diff.plan(maps, start, goal, concentration, samples=1, seed=seed)
    segments = r.info["segments"]
    return {"projected": r.info["projected_waypoints"], "repaired_grid_los": r.info["repaired_segments_grid_los"],
            "repaired_continuous": r.info["repaired_segments"],
            "raw_valid_segments": segments - r.info["raw_invalid_segments"][r.info["selected"]],
            "segments": segments, "deployed_valid": bool(r.info.get("deployed_valid", False)),
            "sample_ms": r.runtime_ms}


@dataclass
class GuidanceAblationSuite:
    """``guidance``: name -> :class:`~smelldiff.diffusion.guidance.Guidance` (``conf/guidance/``);
    paired draws ``seed * 1000 + k``, k < ``seeds``, shared by every guidance. ``scenes``: layout
    kind -> a layout seed (the paper's one scene per kind) or a list of them (a row pools their
    plans), one request of fixed endpoints per layout."""

    scenes: dict  # layout kind: seed or list of seeds
    models: list
    guidance: dict
    seeds: int
    seed: int
    min_distance: float

    def run(self, out_dir):
        out_dir = Path(out_dir)
        cases, rows = [], []
        planners = {(model, name): DiffusionPlanner(model=model, samples=1, guidance=g)
                    for model in self.models for name, g in self.guidance.items()}
        draws = [self.seed * 1000 + k for k in range(self.seeds)]
        for kind, layout_seeds in self.scenes.items():
            layouts = [int(layout_seeds)] if np.ndim(layout_seeds) == 0 else [int(v) for v in layout_seeds]
            requests = []
            for layout_seed in layouts:
                maps = PlanningMaps(procedural_room(kind, layout_seed))
                requests.append((layout_seed, maps, *free_pairs(maps, 1, self.min_distance, layout_seed)[0]))
            for model in self.models:
                row = {"scene": kind, "model": model}
                for name in self.guidance:
                    st = []
                    for layout_seed, maps, start, goal in requests:
                        for s in draws:
                            st.append(x := repair_stats(planners[model, name], maps, start, goal, s))
                            # timings stay out of the per-case file: same seed, same file
                            cases.append({"scene": kind, "layout": layout_seed, "model": model, "guidance": name,
                                          "seed": s, **{k: v for k, v in x.items() if k != "sample_ms"}})
                    row[f"repaired % (grid LoS), {name}"] = pm(
                        [100 * x["repaired_grid_los"] / x["segments"] for x in st])
                    row[f"repaired % (continuous), {name}"] = pm(
                        [100 * x["repaired_continuous"] / x["segments"] for x in st])
                    row[f"projected waypoints, {name}"] = pm([x["projected"] for x in st])
                    row[f"deployed valid, {name}"] = f"{sum(x['deployed_valid'] for x in st)}/{len(st)}"
                rows.append(row)
        per = " per layout" if any(np.ndim(v) for v in self.scenes.values()) else ""
        write_table(out_dir, rows, list(rows[0]), "Guidance ablation: original segments requiring repair (%, mean ± "
                    f"s.d., {self.seeds} seeds{per}) and projected waypoints; guidance settings share checkpoints "
                    "and seeds.", "tab:guidance")
        write_csv(out_dir / "per_case.csv", cases)
        paired = {"paper scale 0": next((n for n, g in self.guidance.items() if g.scale == 0.0), None),
                  "paper scale 5": next((n for n, g in self.guidance.items() if g == Guidance()), None)}
        compared = [{"scene": r["scene"], "model": r["model"],
                     **dict(zip(paired, [str(v) for v in PAPER_GUIDANCE.get((r["scene"], r["model"]), (None, None))],
                                strict=True)),
                     **{f"ours ({name})": r.get(f"repaired % (grid LoS), {name}", "-") for name in self.guidance}}
                    for r in rows]
        (out_dir / "paper_vs_ours.md").write_text(
            "# Guidance ablation: paper vs ours (repaired %, grid line-of-sight test)\n\n"
            f"Ours for the paper's scale 0 is {paired['paper scale 0']!r}, for its scale 5 {paired['paper scale 5']!r}."
            "\n\n" + markdown_table(compared, list(compared[0])))
        return {"rows": rows}
