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

``diffusion_heldout``: requests from data-set layouts never seen in training (the validation
split), both models, scales 0 and 5: raw segment-valid rate, repaired-segment share, projected
waypoints, and deployed validity.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smelldiff.diffusion.datamodule import ProceduralDataModule
from smelldiff.world.frame import from_normalised
from smelldiff.dispersion.domain import FREE, OUTLET
from smelldiff.dispersion.mean_field import MeanFieldSolver
from smelldiff.eval.tables import markdown_table, write_csv, write_table
from smelldiff.planning.astar import AStarPlanner
from smelldiff.planning.diffusion import DiffusionPlanner
from smelldiff.planning.metrics import PathEvaluator
from smelldiff.planning.requests import free_pairs
from smelldiff.world.layouts import procedural_room
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import load_room, room_from_dict

PAPER_PLANNER = {"A*": (0.0302, 0.442, 5.76, 15.2), "gas A*": (0.0455, 0.446, 5.78, 72.3),
                 "guided diff., 1": (0.0313, 0.589, 8.00, 41.7), "guided diff., best 10": (0.0476, 0.547, 9.71, 407.7)}
PAPER_GUIDANCE = {("scattered", "v1"): (8.39, 3.23), ("scattered", "v3"): (7.10, 4.19),
                  ("cluttered", "v1"): (27.74, 7.42), ("cluttered", "v3"): (24.84, 5.81)}


def pm(values) -> str:
    v = np.asarray([x for x in values if x is not None], dtype=float)
    return f"{v.mean():.4g} ± {v.std(ddof=1) if len(v) > 1 else 0.0:.3g}" if len(v) else "-"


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
    world: str = "planning_map"
    pairs: int = 12
    min_distance: float = 3.0
    pair_seed: int = 0
    source: list = field(default_factory=lambda: [2.0, 5.0, 0.5])
    wind: list = field(default_factory=lambda: [0.5, -0.1])
    diffusivity: float = 0.1
    model: str = "v1"
    samples: int = 10
    guidance: float = 5.0
    seed: int = 0

    def run(self, out_dir):
        out_dir = Path(out_dir)
        room = load_room(self.world)
        maps = PlanningMaps(room)
        ppm = common_field(maps, self.source, self.wind, self.diffusivity)
        c = np.clip(ppm / ppm.max(), 0, 1)
        evaluator = PathEvaluator(maps, c)
        astar, gas = AStarPlanner(name="A*"), AStarPlanner(name="gas A*", gas_weight=2.0)
        diff = DiffusionPlanner(model=self.model, samples=self.samples, guidance=self.guidance, seed=self.seed,
                                threads=1)
        AStarPlanner.warm_up()
        diff.warm_up()
        cases = []
        for i, (a, b) in enumerate(free_pairs(maps, self.pairs, self.min_distance, self.pair_seed)):
            for planner in (astar, gas):
                r = planner.plan(maps, a, b, c)
                cases.append(self._row(i, planner.name, r.success, r.metrics, r.runtime_ms, None))
            proposals, ms_batched = diff.propose(maps, a, b, c, seed=self.seed + i)
            # the sequential ten-loop of the paper: the same N draws one batch of 1 at a time
            t0 = time.perf_counter()
            for k in range(self.samples):
                diff.propose(maps, a, b, c, samples=1, seed=self.seed + 1000 * i + k)
            ms_sequential = (time.perf_counter() - t0) * 1e3
            _, ms_one = diff.propose(maps, a, b, c, samples=1, seed=self.seed + i)
            best, sel = diff.select(proposals, maps, evaluator)
            for label, k, ms in (("guided diff., 1", 0, ms_one), ("guided diff., best 10", best, ms_batched)):
                route, report, _ = diff.deploy(maps, proposals[k])
                info = {"projected": report.projected, "repaired": report.invalid_continuous}
                m = evaluator(route) if route is not None else None
                cases.append(self._row(i, label, m is not None and m.valid, m, ms,
                                       sel["raw_invalid_segments"][k] == 0, sequential_ms=ms_sequential
                                       if label.endswith("10") else None, **info))
        rows = []
        for label in PAPER_PLANNER:
            sel = [r for r in cases if r["planner"] == label]
            ok = [r for r in sel if r["success"]]
            row = {"planner": label, "success": f"{len(ok)}/{len(sel)}",
                   "exposure": pm([r["exposure"] for r in ok]), "clearance (m)": pm([r["clearance"] for r in ok]),
                   "length (m)": pm([r["length"] for r in ok]), "runtime (ms)": pm([r["runtime_ms"] for r in sel])}
            if label.startswith("guided"):
                row["raw segment-valid"] = f"{sum(bool(r['raw_valid']) for r in sel)}/{len(sel)}"
            if label.endswith("10"):
                row["best-10 sequential (ms)"] = pm([r["sequential_ms"] for r in sel])
            rows.append(row)
        cols = ["planner", "success", "exposure", "clearance (m)", "length (m)", "runtime (ms)", "raw segment-valid",
                "best-10 sequential (ms)"]
        write_table(out_dir, rows, cols, f"Controlled planner comparison on {room.name} (mean ± s.d. over successes; "
                    f"diffusion: {self.model}, guidance {self.guidance}, deployed routes; 1 torch thread).",
                    "tab:planner")
        write_csv(out_dir / "per_case.csv", cases)
        paper_cols = ["paper exposure", "paper clearance (m)", "paper length (m)", "paper runtime (ms)"]
        compared = [{"planner": r["planner"],
                     **dict(zip(paper_cols, map(str, PAPER_PLANNER[r["planner"]]), strict=True)),
                     "ours": f"exposure {r['exposure']}, clearance {r['clearance (m)']}, length {r['length (m)']}, "
                             f"runtime {r['runtime (ms)']}"} for r in rows]
        (out_dir / "paper_vs_ours.md").write_text(
            "# Planner comparison: paper vs ours\n\n" + markdown_table(compared, ["planner", *paper_cols, "ours"])
            + "\nOur map, field and pairs are this suite's config (the paper's map is not published).\n")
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
            "segments": segments, "deployed_valid": bool(r.success and r.metrics.valid), "sample_ms": r.runtime_ms}


@dataclass
class HeldOutRequest:
    """One request of the validation split: its index there, layout, maps, endpoints (m) and the
    layout's concentration scaled to [0, 1]."""

    index: int
    layout: int
    maps: PlanningMaps
    start: np.ndarray
    goal: np.ndarray
    concentration: np.ndarray


def held_out_requests(dm: ProceduralDataModule, n: int, seed: int) -> list[HeldOutRequest]:
    """``n`` requests drawn (seeded, without replacement) from ``dm``'s validation split, which
    holds layouts never seen in training; the maps of each are built once."""
    dm.setup()
    arrays, config = dm.arrays, dm.manifest["config"]
    slot = {int(k): i for i, k in enumerate(arrays["layout_index"])}
    picks = np.random.default_rng(seed).choice(len(dm.val_set), size=min(n, len(dm.val_set)), replace=False)
    requests = []
    for k in picks:
        item = dm.val_set[int(k)]
        layout = int(item["layout"])
        i = slot[layout]
        room = room_from_dict({"name": f"layout_{layout}", "size": config["size"], "resolution": config["resolution"]})
        c = arrays["concentration"][i]
        requests.append(HeldOutRequest(int(k), layout, PlanningMaps.from_occupancy(room, arrays["occupancy"][i]),
                                       from_normalised(item["start"].numpy(), config["size"]),
                                       from_normalised(item["goal"].numpy(), config["size"]),
                                       np.clip(c / max(float(c.max()), 1e-12), 0, 1)))
    return requests


@dataclass
class GuidanceAblationSuite:
    scenes: dict = field(default_factory=lambda: {"scattered": 11, "cluttered": 12})  # layout kind: seed
    models: list = field(default_factory=lambda: ["v1", "v3"])
    scales: list = field(default_factory=lambda: [0.0, 5.0])
    seeds: int = 10
    min_distance: float = 6.0

    def run(self, out_dir):
        out_dir = Path(out_dir)
        cases, rows = [], []
        planners = {(model, scale): DiffusionPlanner(model=model, samples=1, guidance=scale)
                    for model in self.models for scale in self.scales}
        for kind, layout_seed in self.scenes.items():
            room = procedural_room(kind, layout_seed)
            maps = PlanningMaps(room)
            start, goal = free_pairs(maps, 1, self.min_distance, layout_seed)[0]
            for model in self.models:
                stats = {}
                for scale in self.scales:
                    diff = planners[model, scale]
                    stats[scale] = [repair_stats(diff, maps, start, goal, s) for s in range(self.seeds)]
                    # timings stay out of the per-case file: same seed, same file
                    cases += [{"scene": kind, "model": model, "scale": scale, "seed": s,
                               **{k: v for k, v in st.items() if k != "sample_ms"}}
                              for s, st in enumerate(stats[scale])]
                row = {"scene": kind, "model": model}
                for scale in self.scales:
                    st = stats[scale]
                    row[f"repaired % (grid LoS), scale {scale:g}"] = pm(
                        [100 * x["repaired_grid_los"] / x["segments"] for x in st])
                    row[f"repaired % (continuous), scale {scale:g}"] = pm(
                        [100 * x["repaired_continuous"] / x["segments"] for x in st])
                    row[f"projected waypoints, scale {scale:g}"] = pm([x["projected"] for x in st])
                    row[f"deployed valid, scale {scale:g}"] = f"{sum(x['deployed_valid'] for x in st)}/{len(st)}"
                rows.append(row)
        write_table(out_dir, rows, list(rows[0]), "Guidance ablation: original segments requiring repair (%, mean ± "
                    f"s.d., {self.seeds} seeds) and projected waypoints; scales share checkpoints and seeds.",
                    "tab:guidance")
        write_csv(out_dir / "per_case.csv", cases)
        compared = [{"scene": r["scene"], "model": r["model"],
                     **dict(zip(("paper scale 0", "paper scale 5"),
                                [str(v) for v in PAPER_GUIDANCE.get((r["scene"], r["model"]), (None, None))],
                                strict=True)),
                     **{f"ours scale {s}": r.get(f"repaired % (grid LoS), scale {s:g}", "-") for s in (0, 5)}}
                    for r in rows]
        (out_dir / "paper_vs_ours.md").write_text(
            "# Guidance ablation: paper vs ours (repaired %, grid line-of-sight test)\n\n"
            + markdown_table(compared, list(compared[0])))
        return {"rows": rows}


@dataclass
class DiffusionHeldOutSuite:
    data: dict = field(default_factory=lambda: {"out_dir": "data/procedural_paper", "val_fraction": 0.1, "seed": 0})
    models: list = field(default_factory=lambda: ["v1", "v3"])
    scales: list = field(default_factory=lambda: [0.0, 5.0])
    requests: int = 100
    seed: int = 0

    def run(self, out_dir):
        out_dir = Path(out_dir)
        requests = held_out_requests(ProceduralDataModule(**self.data, map_size=(60, 100), augment=False),
                                     self.requests, self.seed)
        rows, cases = [], []
        for model in self.models:
            for scale in self.scales:
                diff = DiffusionPlanner(model=model, samples=1, guidance=scale, seed=self.seed)
                st = []
                for q in requests:
                    x = repair_stats(diff, q.maps, q.start, q.goal, concentration=q.concentration)
                    st.append(x)
                    cases.append({"model": model, "scale": scale, "request": q.index, "layout": q.layout,
                                  "raw_valid_segments": x["raw_valid_segments"],
                                  "raw_valid_route": x["raw_valid_segments"] == x["segments"],
                                  **{key: x[key] for key in ("projected", "repaired_continuous", "repaired_grid_los",
                                                             "deployed_valid", "sample_ms")}})
                n = len(st)
                rows.append({"model": model, "scale": scale,
                             "raw segment-valid rate": float(np.mean([x["raw_valid_segments"] / x["segments"]
                                                                      for x in st])),
                             "raw route-valid": f"{sum(x['raw_valid_segments'] == x['segments'] for x in st)}/{n}",
                             "repaired segments % (continuous)": 100 * float(np.mean(
                                 [x["repaired_continuous"] / x["segments"] for x in st])),
                             "repaired segments % (grid LoS)": 100 * float(np.mean(
                                 [x["repaired_grid_los"] / x["segments"] for x in st])),
                             "projected waypoints": pm([x["projected"] for x in st]),
                             "deployed valid": f"{sum(x['deployed_valid'] for x in st)}/{n}"})
        write_table(out_dir, rows, list(rows[0]), f"{len(requests)} held-out requests (validation layouts never seen "
                    "in training): raw validity, repair workload and deployed validity.", "tab:heldout")
        write_csv(out_dir / "per_case.csv", cases)
        return {"rows": rows}
