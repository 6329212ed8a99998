"""``diffusion_heldout``: the released denoisers on requests from data-set layouts never seen in
training (the validation split of ``procedural_paper``), judged on their raw proposals beside two
baselines, the straight line and the expert (the data set's A* route for the same request).

Rows per model: one proposal for each guidance of the suite (``conf/guidance/``), one unguided
proposal with the map withheld (the maps of an empty room, same seeds: a model that uses the map
loses validity), and best-of-N with the suite's best-of guidance (selection by the planner's rule;
"any valid" counts requests where at least one of the N raw proposals is valid). Columns: raw
segment-valid rate and valid routes (continuous checker, inflated map), the repair workload of
deploying the route (projected waypoints, repaired segments) and the raw length against the
expert's (median ratio). Timings go to ``timings.csv`` so that ``per_case.csv`` is reproducible
byte for byte.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from smelldiff.data.generate import DatasetSpec
from smelldiff.diffusion.datamodule import ProceduralDataModule
from smelldiff.eval.tables import markdown_table, write_csv, write_table
from smelldiff.planning.diffusion import DiffusionPlanner, deploy_route
from smelldiff.planning.metrics import PathEvaluator
from smelldiff.world.frame import from_normalised
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.paths import path_length
from smelldiff.world.room import room_from_dict
from smelldiff.world.segments import path_segment_validity


@dataclass
class HeldOutRequest:
    """One request of the validation split: its index there, layout, maps, endpoints (m), the
    expert route (H, 2) m and the layout's concentration scaled to [0, 1]."""

    index: int
    layout: int
    maps: PlanningMaps
    start: np.ndarray
    goal: np.ndarray
    expert: np.ndarray
    concentration: np.ndarray

    def withheld(self) -> PlanningMaps:
        """The maps of the same room with nothing in it (what a model sees when the map is withheld)."""
        return PlanningMaps.from_occupancy(self.maps.room, np.zeros(self.maps.grid.shape, dtype=bool))


def held_out_requests(dm: ProceduralDataModule, n: int, seed: int, split: str = "val") -> list[HeldOutRequest]:
    """``n`` requests drawn (seeded, without replacement) from ``dm``'s validation split, which
    holds layouts never seen in training (``split="train"``: from the training split); the maps of
    each are built once."""
    dm.setup()
    arrays, config = dm.arrays, dm.manifest["config"]
    dataset = {"val": dm.val_set, "train": dm.train_set}[split]
    slot = {int(k): i for i, k in enumerate(arrays["layout_index"])}
    picks = np.random.default_rng(seed).choice(len(dataset), size=min(n, len(dataset)), replace=False)
    requests = []
    for k in picks:
        item = dataset[int(k)]
        layout = int(item["layout"])
        i = slot[layout]
        room = room_from_dict({"name": f"layout_{layout}", "size": config["size"], "resolution": config["resolution"]})
        c = arrays["concentration"][i]
        expert = from_normalised(item["x0"].numpy(), config["size"])
        requests.append(HeldOutRequest(int(k), layout, PlanningMaps.from_occupancy(room, arrays["occupancy"][i]),
                                       expert[0], expert[-1], expert, np.clip(c / max(float(c.max()), 1e-12), 0, 1)))
    return requests


def raw_route_stats(maps: PlanningMaps, raw: np.ndarray, expert: np.ndarray | None = None) -> dict:
    """Raw validity of a route (H, 2) m and the workload of deploying it (projection + A* repair)."""
    valid = path_segment_validity(maps.inflated, maps.grid.resolution, raw)
    route, report, _ = deploy_route(maps, raw)
    out = {"raw_valid_segments": int(valid.sum()), "segments": len(valid), "raw_valid_route": bool(valid.all()),
           "projected": report.projected, "repaired_continuous": report.invalid_continuous,
           "repaired_grid_los": report.invalid_grid_los,
           "deployed_valid": bool(route is not None and PathEvaluator(maps)(route).valid),
           "raw_length": float(path_length(raw))}
    if expert is not None:
        out["length_ratio"] = out["raw_length"] / max(float(path_length(expert)), 1e-12)
    return out


def summary(label: str, model: str, guidance: str, samples: int, stats: list[dict], any_valid=None) -> dict:
    """One table row from the per-request stats of one proposal kind."""
    n = len(stats)
    row = {"proposal": label, "model": model, "guidance": guidance, "samples": samples,
           "raw segment-valid rate": float(np.mean([x["raw_valid_segments"] / x["segments"] for x in stats])),
           "raw valid routes": f"{sum(x['raw_valid_route'] for x in stats)}/{n}",
           "any of N valid": "-" if any_valid is None else f"{sum(any_valid)}/{n}",
           "repaired segments % (continuous)": 100 * float(np.mean([x["repaired_continuous"] / x["segments"]
                                                                    for x in stats])),
           "projected waypoints": float(np.mean([x["projected"] for x in stats])),
           "deployed valid": f"{sum(x['deployed_valid'] for x in stats)}/{n}",
           "raw length / expert (median)": float(np.median([x["length_ratio"] for x in stats]))}
    return row


def write_latency(out_dir: Path, rows: list[dict], timings: list[dict]) -> Path:
    """``timings.md``: median sampling time per table row (kept apart from the reproducible tables)."""
    latency = [{"proposal": r["proposal"], "model": r["model"], "guidance": r["guidance"], "samples": r["samples"],
                "sampling ms (median)": float(np.median([float(t["sample_ms"]) for t in timings
                                                         if (t["proposal"], t["model"], t["guidance"]) ==
                                                         (r["proposal"], r["model"], r["guidance"])]))}
               for r in rows if r["model"] != "-" and "withheld" not in r["proposal"]]
    path = Path(out_dir) / "timings.md"
    path.write_text("Sampling time per request (this machine, default threads; the benchmark measures latency "
                    "properly)\n\n" + markdown_table(latency, list(latency[0])))
    return path


@dataclass
class DiffusionHeldOutSuite:
    data: DatasetSpec  # the held-out requests come from its validation layouts
    models: list
    guidance: dict
    best_of: int
    best_of_guidance: str
    map_ablation: bool
    samplers: list  # extra rows with best_of_guidance: DiffusionPlanner sampling fields, e.g. {ddim_steps: 16, eta: 1},
    # and optionally models: [...], the models the row is for (default: every model)
    requests: int
    seed: int

    def __post_init__(self):
        self.guidance = {name: g for name, g in self.guidance.items() if g is not None}  # null: left out
        if self.best_of_guidance not in self.guidance:
            raise ValueError(f"best_of_guidance {self.best_of_guidance!r} is not one of the suite's guidance "
                             f"{sorted(self.guidance)}")

    def run(self, out_dir):
        out_dir = Path(out_dir)
        requests = held_out_requests(ProceduralDataModule(self.data, map_size=(60, 100), augment=False),
                                     self.requests, self.seed)
        rows, cases, timings = [], [], []

        def record(label, model, guidance, samples, stats, any_valid=None, ms=None):
            rows.append(summary(label, model, guidance, samples, stats, any_valid))
            for q, x in zip(requests, stats, strict=True):
                cases.append({"proposal": label, "model": model, "guidance": guidance, "request": q.index,
                              "layout": q.layout, **x})
            if ms is not None:
                timings.extend({"proposal": label, "model": model, "guidance": guidance, "request": q.index,
                                "sample_ms": t} for q, t in zip(requests, ms, strict=True))

        record("straight line", "-", "-", 1,
               [raw_route_stats(q.maps, np.linspace(q.start, q.goal, len(q.expert)), q.expert) for q in requests])
        record("expert (A*)", "-", "-", 1, [raw_route_stats(q.maps, q.expert, q.expert) for q in requests])
        def one_proposal(diff: DiffusionPlanner) -> tuple[list[dict], list[float]]:
            stats, ms = [], []
            for q in requests:
                (raw,), t = diff.propose(q.maps, q.start, q.goal, q.concentration, samples=1)
                stats.append(raw_route_stats(q.maps, raw, q.expert))
                ms.append(t)
            return stats, ms

        unguided = next((name for name, g in self.guidance.items() if g.scale == 0.0), None)
        for model in self.models:
            for name, guidance in self.guidance.items():
                diff = DiffusionPlanner(model=model, samples=1, guidance=guidance, seed=self.seed)
                stats, ms = one_proposal(diff)
                record("one proposal", model, name, 1, stats, ms=ms)
                if self.map_ablation and name == unguided:
                    stats = []
                    for q in requests:
                        (raw,), _ = diff.propose(q.withheld(), q.start, q.goal, None)
                        stats.append(raw_route_stats(q.maps, raw, q.expert))
                    record("one proposal, map withheld", model, name, 1, stats)
            for fields in [{}, *self.samplers]:
                sampling = dict(fields)
                if model not in sampling.pop("models", [model]):
                    continue
                diff = DiffusionPlanner(model=model, samples=self.best_of, seed=self.seed,
                                        guidance=self.guidance[self.best_of_guidance], **sampling)
                named = ([diff.sampler] if sampling else []) + ([diff.backend] if "backend" in sampling else [])
                sampler = "".join(f", {v}" for v in named)
                if sampling:
                    stats, ms = one_proposal(diff)  # the first draw of the same seed, as a planner of one sample
                    record(f"one proposal{sampler}", model, self.best_of_guidance, 1, stats, ms=ms)
                stats, any_valid, ms = [], [], []
                for q in requests:
                    proposals, t = diff.propose(q.maps, q.start, q.goal, q.concentration)
                    best, sel = diff.select(proposals, q.maps, PathEvaluator(q.maps, q.concentration))
                    stats.append(raw_route_stats(q.maps, proposals[best], q.expert))
                    any_valid.append(sel["raw_valid_proposals"] > 0)
                    ms.append(t)
                record(f"best of {self.best_of}{sampler}", model, self.best_of_guidance, self.best_of, stats,
                       any_valid, ms)
        write_table(out_dir, rows, list(rows[0]), f"{len(requests)} requests from the validation layouts of "
                    f"{self.data.name}: raw proposals against the straight line and the expert; "
                    "repair workload and validity of the deployed route.", "tab:heldout")
        write_csv(out_dir / "per_case.csv", cases)
        write_csv(out_dir / "timings.csv", timings)
        write_latency(out_dir, rows, timings)
        return {"rows": rows}
