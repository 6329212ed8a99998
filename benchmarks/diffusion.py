"""Diffusion planner speed, one CPU thread (torch and BLAS), after an untimed warm-up, all in one
run: one proposal; best-of-10 batched vs ten sequential single-proposal loops; v1 and v3; DDIM
with 8 and 16 steps vs DDPM-64 in time and raw segment validity (on requests from held-out
layouts); the fused numba sampler (the planner's default) against the torch reference loop on the
same requests (DDPM-64). Targets: one v1 proposal <= 10 ms, batched best-of-10 <= 20 ms (paper:
41.7 ms and 407.7 ms for v1)."""

from __future__ import annotations

import numpy as np
import torch

from benchmarks.common import write
from smelldiff.diffusion.datamodule import ProceduralDataModule
from smelldiff.eval.diffusion_planning import held_out_requests
from smelldiff.eval.tables import markdown_table
from smelldiff.planning.diffusion import DiffusionPlanner
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import load_room
from smelldiff.world.segments import path_segment_validity

REPEATS = 20
VALIDITY_REQUESTS = 50


def timed(planner, maps, a, b, samples, seed):
    return planner.propose(maps, a, b, samples=samples, seed=seed)[1]


def main() -> None:
    torch.set_num_threads(1)
    maps = PlanningMaps(load_room("planning_map"))
    a, b = np.array([1.0, 1.0]), np.array([9.0, 5.0])
    requests = held_out_requests(ProceduralDataModule("data/procedural_paper", map_size=(60, 100), augment=False),
                                 VALIDITY_REQUESTS, 0)
    rows = []
    for model in ("v1", "v3"):
        for steps, backend in ((None, "fused"), (None, "torch"), (16, "fused"), (8, "fused")):
            planner = DiffusionPlanner(model=model, samples=10, guidance=5.0, ddim_steps=steps, threads=1,
                                       backend=backend)
            planner.warm_up()
            one = [timed(planner, maps, a, b, 1, s) for s in range(REPEATS)]
            batched = [timed(planner, maps, a, b, 10, s) for s in range(REPEATS)]
            seq = [sum(timed(planner, maps, a, b, 1, 100 * s + k) for k in range(10)) for s in range(5)]
            valid = []
            for q in requests if backend == "fused" else []:
                raw, _ = planner.propose(q.maps, q.start, q.goal, samples=1, seed=q.index)
                valid.append(path_segment_validity(q.maps.inflated, q.maps.grid.resolution, raw[0]).mean())
            rows.append({"model": model, "sampler": "DDPM-64" if steps is None else f"DDIM-{steps}", "backend": backend,
                         "one_proposal_ms": float(np.median(one)), "best_of_10_batched_ms": float(np.median(batched)),
                         "best_of_10_sequential_ms": float(np.median(seq)),
                         "raw_segment_validity": float(np.mean(valid)) if valid else None})
    lines = ["# Diffusion planner benchmark (1 CPU thread, guidance 5, after warm-up)", "",
             f"Medians of {REPEATS} runs (sequential: 5 runs of ten single-proposal loops); raw segment validity "
             f"of one unrepaired proposal on {VALIDITY_REQUESTS} requests from held-out layouts.", ""]
    shown = [{"model": r["model"], "sampler": r["sampler"], "backend": r["backend"],
              "one proposal (ms)": f"{r['one_proposal_ms']:.1f}",
              "best-of-10 batched (ms)": f"{r['best_of_10_batched_ms']:.1f}",
              "best-of-10 sequential (ms)": f"{r['best_of_10_sequential_ms']:.1f}",
              "raw segment validity": None if r["raw_segment_validity"] is None else f"{r['raw_segment_validity']:.3f}"}
             for r in rows]
    lines.append(markdown_table(shown, list(shown[0])).rstrip("\n"))
    for model in ("v1", "v3"):
        f, t = (next(r for r in rows if r["model"] == model and r["sampler"] == "DDPM-64" and r["backend"] == b)
                for b in ("fused", "torch"))
        lines.append(f"\n{model} DDPM-64, torch time / fused time: one proposal "
                     f"{t['one_proposal_ms'] / f['one_proposal_ms']:.1f}x, best-of-10 batched "
                     f"{t['best_of_10_batched_ms'] / f['best_of_10_batched_ms']:.1f}x.")
    lines += ["", "Paper (v1): one proposal 41.7 ms, best-of-ten sequential 407.7 ms. Targets: <= 10 ms and "
              "batched <= 20 ms."]
    write("diffusion", rows, "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
