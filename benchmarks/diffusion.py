"""Diffusion planner speed, one CPU thread, after an untimed warm-up, all in one run: one proposal,
best-of-10 batched and ten sequential single-proposal loops, for every released model with the
step in torch eager, ONNX Runtime, ``torch.compile`` and OpenVINO (float32 and bfloat16): DDPM-64
and DDIM with 16 and 8 steps with the paper's guidance, and the planner as deployed (its default
guidance, ``segments_refined``) with DDPM-64, DDIM-8 and the ancestral DDPM sampler on 16 and 10
strided steps (DDIM with eta 1). Raw segment validity of one guided proposal on requests from
held-out layouts goes beside each sampler, so speed is never read without quality. Targets (issue:
latency a constraint, quality first): one proposal <= 41.7 ms, best-of-10 batched <= 40.8 ms
(paper: 41.7 ms and 407.7 ms sequential, v1). The summary names each model's fastest backend and
whether the planner as deployed meets the targets."""

from __future__ import annotations

import numpy as np
import torch
from hydra.utils import instantiate

from benchmarks.common import write
from smelldiff.data.generate import dataset_spec
from smelldiff.diffusion.datamodule import ProceduralDataModule
from smelldiff.diffusion.guidance import Guidance
from smelldiff.diffusion.step_backends import precision_of
from smelldiff.eval.diffusion_heldout import held_out_requests
from smelldiff.eval.tables import markdown_table
from smelldiff.planning.diffusion import BACKENDS, DiffusionPlanner
from smelldiff.planning.requests import planner_config
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import load_room
from smelldiff.world.segments import path_segment_validity

REPEATS = 20
VALIDITY_REQUESTS = 50
TARGET_ONE_MS, TARGET_BATCHED_MS = 41.7, 40.8
# with the paper's guidance: DDPM-64 on every sampling backend (BACKENDS), and DDIM on 16 and 8 steps: (steps, backend)
SAMPLERS = {"v1": [(None, b) for b in BACKENDS],
            "v3": [*((None, b) for b in BACKENDS), (16, "onnx"), (8, "onnx")],
            "v4": [*((None, b) for b in BACKENDS), (16, "torch"), (16, "onnx"), (8, "torch"), (8, "onnx")],
            "v4_c128": [*((None, b) for b in BACKENDS), (16, "onnx"), (8, "onnx")]}
# with the planner's default guidance: (steps, eta, backend)
DEPLOYED = [(None, 0.0, "compile"), (None, 0.0, "onnx"), (8, 0.0, "onnx"), (16, 1.0, "torch"), (16, 1.0, "onnx"),
            (16, 1.0, "openvino"), (16, 1.0, "openvino_bf16"), (16, 1.0, "auto"), (10, 1.0, "onnx"),
            (10, 1.0, "compile")]


def timed(planner, maps, a, b, samples, seed):
    return planner.propose(maps, a, b, samples=samples, seed=seed)[1]


def main() -> None:
    torch.set_num_threads(1)
    maps = PlanningMaps(load_room("planning_map"))
    a, b = np.array([1.0, 1.0]), np.array([9.0, 5.0])
    loader = ProceduralDataModule(dataset_spec("procedural_paper"), map_size=(60, 100), augment=False)
    requests = held_out_requests(loader, VALIDITY_REQUESTS, 0)
    config = planner_config("diffusion")  # conf/planner/diffusion.yaml
    deployed = instantiate(config["guidance"])
    guidances = {"paper": Guidance(), "deployed": deployed}
    rows = []
    for model, samplers in SAMPLERS.items():
        runs = [(s, 0.0, b, "paper") for s, b in samplers] + [(s, e, b, "deployed") for s, e, b in DEPLOYED]
        for steps, eta, backend, guidance in runs:
            planner = DiffusionPlanner(model=model, samples=10, guidance=guidances[guidance], ddim_steps=steps,
                                       eta=eta, threads=1, backend=backend)
            for n in (1, 10):  # compile specialises on the batch size: warm both
                planner.propose(maps, a, b, samples=n, seed=0)
            one = [timed(planner, maps, a, b, 1, s) for s in range(REPEATS)]
            batched = [timed(planner, maps, a, b, 10, s) for s in range(REPEATS)]
            seq = [sum(timed(planner, maps, a, b, 1, 100 * s + k) for k in range(10)) for s in range(5)]
            valid = []
            for q in requests:
                raw, _ = planner.propose(q.maps, q.start, q.goal, q.concentration, samples=1, seed=q.index)
                valid.append(path_segment_validity(q.maps.inflated, q.maps.grid.resolution, raw[0]).mean())
            rows.append({"model": model, "sampler": planner.sampler, "backend": backend,
                         "ran as": planner.backend_ran + (" (fallback: no bfloat16 units)" if backend ==
                                                          "openvino_bf16" and precision_of(planner.stepper) != "bf16"
                                                          else ""),
                         "guidance": guidance,
                         "one_proposal_ms": float(np.median(one)), "best_of_10_batched_ms": float(np.median(batched)),
                         "best_of_10_sequential_ms": float(np.median(seq)),
                         "raw_segment_validity": float(np.mean(valid))})
            print(rows[-1], flush=True)
    lines = ["# Diffusion planner benchmark (1 CPU thread, after warm-up)", "",
             "Backend auto picks openvino_bf16 where the CPU has bfloat16 units and openvino elsewhere; "
             "'ran as' is the backend and precision that ran.", "",
             f"Medians of {REPEATS} runs (sequential: 5 runs of ten single-proposal loops); raw segment validity "
             f"of one unrepaired guided proposal on {VALIDITY_REQUESTS} requests from held-out layouts. Guidance: "
             f"the paper's, or the planner's as deployed ({deployed}).", ""]
    shown = [{"model": r["model"], "sampler": r["sampler"], "backend": r["backend"], "ran as": r["ran as"],
              "guidance": r["guidance"],
              "one proposal (ms)": f"{r['one_proposal_ms']:.1f}",
              "best-of-10 batched (ms)": f"{r['best_of_10_batched_ms']:.1f}",
              "best-of-10 sequential (ms)": f"{r['best_of_10_sequential_ms']:.1f}",
              "raw segment validity": f"{r['raw_segment_validity']:.3f}"} for r in rows]
    lines.append(markdown_table(shown, list(shown[0])).rstrip("\n"))
    lines += ["", "## Best backend per model (DDPM-64, the paper's guidance)", ""]
    for model in SAMPLERS:
        ddpm = [r for r in rows if r["model"] == model and r["sampler"] == "DDPM-64" and r["guidance"] == "paper"]
        best = min(ddpm, key=lambda r: r["best_of_10_batched_ms"])
        misses = best["one_proposal_ms"] > TARGET_ONE_MS or best["best_of_10_batched_ms"] > TARGET_BATCHED_MS
        lines.append(f"- {model}: {best['backend']} ({best['one_proposal_ms']:.1f} ms one, "
                     f"{best['best_of_10_batched_ms']:.1f} ms batched; {'misses' if misses else 'meets'} the targets).")
    planner = instantiate(config)
    row = next(r for r in rows if r["guidance"] == "deployed" and (r["model"], r["sampler"], r["backend"])
               == (planner.model, planner.sampler, planner.backend))
    meets = row["one_proposal_ms"] <= TARGET_ONE_MS and row["best_of_10_batched_ms"] <= TARGET_BATCHED_MS
    lines += ["", f"The planner as deployed (conf/planner/diffusion.yaml: {row['model']}, {row['sampler']}, "
              f"{row['backend']}, ran as {row['ran as']}): {row['one_proposal_ms']:.1f} ms one, "
              f"{row['best_of_10_batched_ms']:.1f} ms "
              f"best of 10 batched; it {'meets' if meets else 'misses'} the targets."]
    lines += ["", f"Paper (v1): one proposal 41.7 ms, best-of-ten sequential 407.7 ms. Targets: one proposal <= "
              f"{TARGET_ONE_MS} ms, best-of-10 batched <= {TARGET_BATCHED_MS} ms."]
    write("diffusion", rows, "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
