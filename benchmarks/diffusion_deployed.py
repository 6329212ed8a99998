"""The deployed diffusion planners' latency on this CPU, one thread, after an untimed warm-up: one
proposal and ten batched (``DiffusionPlanner.propose`` on ``planning_map``, median of 20), for
``conf/planner/diffusion.yaml`` (DDPM-16), ``diffusion_fast.yaml`` (DDPM-4) and the distilled
4-step student (v4_c128_student4 on its own steps), each on the configured backend (``auto``: what
it resolves to here) beside torch eager and float32 OpenVINO, in one run. The short companion of
``benchmarks/diffusion.py`` (every model, sampler and backend, with quality), for reading the
deployed numbers on a new machine in a minute. Targets: one proposal <= 10 ms and ten batched
<= 40.8 ms on a CPU without bfloat16 units."""

from __future__ import annotations

import numpy as np
import torch
from hydra.utils import instantiate

from benchmarks.common import write
from smelldiff.eval.tables import markdown_table
from smelldiff.planning.requests import planner_config
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import load_room

REPEATS = 20
TARGET_ONE_MS, TARGET_BATCHED_MS = 10.0, 40.8


def main() -> None:
    torch.set_num_threads(1)
    maps = PlanningMaps(load_room("planning_map"))
    a, b = np.array([1.0, 1.0]), np.array([9.0, 5.0])
    configs = {"diffusion": planner_config("diffusion"), "diffusion_fast": planner_config("diffusion_fast"),
               "diffusion, distilled student": planner_config("diffusion") | {
                   "model": "v4_c128_student4", "ddim_steps": None, "eta": 0.0}}
    rows = []
    for name, config in configs.items():
        for backend in dict.fromkeys([config["backend"], "openvino", "torch"]):
            planner = instantiate(config | {"backend": backend, "threads": 1})
            for n in (1, 10):
                planner.propose(maps, a, b, samples=n, seed=0)
            one = [planner.propose(maps, a, b, samples=1, seed=s)[1] for s in range(REPEATS)]
            ten = [planner.propose(maps, a, b, samples=10, seed=s)[1] for s in range(REPEATS)]
            rows.append({"planner": name, "backend": backend, "ran as": planner.backend_ran, "model": planner.model,
                         "sampler": planner.sampler, "one proposal (ms)": round(float(np.median(one)), 1),
                         "ten batched (ms)": round(float(np.median(ten)), 1)})
            print(rows[-1], flush=True)
    text = ("# The deployed diffusion planners on this CPU (1 thread, after warm-up)\n\n"
            f"conf/planner/diffusion.yaml and diffusion_fast.yaml as deployed (guidance included), and the "
            f"distilled student on its own steps; medians of {REPEATS}. \"ran as\" names the backend and "
            f"precision that ran (auto falls back to float32 OpenVINO where the CPU has no bfloat16 units). "
            f"Targets on a CPU without bfloat16 units: one proposal <= {TARGET_ONE_MS} ms, ten batched <= "
            f"{TARGET_BATCHED_MS} ms.\n\n" + markdown_table(rows, list(rows[0])))
    write("diffusion_deployed", rows, text)


if __name__ == "__main__":
    main()
