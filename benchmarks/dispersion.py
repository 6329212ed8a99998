"""Dispersion speed: filament-steps per second, the time-averaged z = 0.5 m field of one source in
reference_room (300 s simulated, dt 0.1 s, inlet 0.5 m/s), and a mean-field solve for a further
source after the factorisation. Targets: >= 1e6 filament-steps/s, <= 10 s, <= 0.1 s."""

from __future__ import annotations

import time

import numpy as np

from benchmarks.common import measure_table, write
from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig, FilamentSimulation
from smelldiff.dispersion.scene import AveragingConfig, mean_field_plane, time_averaged_plane
from smelldiff.flow.backends import BuiltinFlow
from smelldiff.world.room import load_room

SOURCE = (2.0, 2.55, 0.5)


def main() -> None:
    room = load_room("reference_room")
    domain = DispersionDomain.build(room, BuiltinFlow(speed=0.5).solve(room))
    warm = FilamentSimulation(domain, [SOURCE], 1.0, FilamentConfig(), seed=0, duration=2)
    warm.run(1.0)  # compile / load the kernels outside the timers
    time_averaged_plane(domain, "ethanol", SOURCE, averaging=AveragingConfig(duration=3, spin_up=1), cache=False)

    sim = FilamentSimulation(domain, [SOURCE], 1.0, FilamentConfig(), seed=0, duration=300)
    t0 = time.perf_counter()
    sim.run(300.0)
    sim_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    time_averaged_plane(domain, "ethanol", SOURCE, FilamentConfig(), AveragingConfig(), cache=False)
    average_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    _, solver = mean_field_plane(domain, "ethanol", SOURCE)
    factor_s = time.perf_counter() - t0
    further = []
    for source in ([7.0, 1.0, 0.5], [8.0, 5.0, 0.5], [3.0, 4.5, 0.5]):
        t0 = time.perf_counter()
        mean_field_plane(domain, "ethanol", source, solver=solver)
        further.append(time.perf_counter() - t0)
    rows = [{"filament_steps": sim.filament_steps, "simulate_300s_s": sim_s,
             "filament_steps_per_s": sim.filament_steps / sim_s, "time_averaged_plane_s": average_s,
             "mean_field_first_source_s": factor_s, "mean_field_further_source_s": float(np.median(further))}]
    r = rows[0]
    title = "Dispersion benchmark: reference_room, inlet 0.5 m/s, one ethanol source at (2.0, 2.55, 0.5) m"
    text = measure_table(title, [
        ("filament-steps per second (300 s, dt 0.1 s)", f"{r['filament_steps_per_s']:.3g}", ">= 1e6"),
        ("time-averaged z = 0.5 m field, 300 s simulated", f"{r['time_averaged_plane_s']:.2f} s", "<= 10 s"),
        ("mean field: factorisation + first source", f"{r['mean_field_first_source_s']:.2f} s", "-"),
        ("mean field: further source (median of 3)", f"{r['mean_field_further_source_s'] * 1e3:.1f} ms", "<= 100 ms"),
    ])
    write("dispersion", rows, text)


if __name__ == "__main__":
    main()
