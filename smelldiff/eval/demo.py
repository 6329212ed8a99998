"""The embedded default end to end (``smelldiff demo``): writes a report folder."""

from __future__ import annotations

import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from tqdm import tqdm

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.dispersion.gases import gas_catalogue
from smelldiff.dispersion.scene import AveragingConfig, time_averaged_plane
from smelldiff.eval.dispersion_figures import plot_gas_planes
from smelldiff.eval.flow_figures import plot_flows
from smelldiff.eval.report_html import write_html
from smelldiff.eval.runner import compose_suite
from smelldiff.flow.backends import BuiltinFlow
from smelldiff.world.room import load_room

DEMO_INLET_SPEEDS = (0.1, 0.5, 1.0)  # m/s, the paper's inlet settings
DEMO_SOURCE = (2.0, 2.55, 0.5)  # m; one leak position for every gas in the dispersion figure


@contextmanager
def stage(name: str):
    """Print one progress line per stage, with its wall time."""
    print(f"[demo] {name} ...", flush=True)
    t0 = time.perf_counter()
    yield
    print(f"[demo] {name}: done in {time.perf_counter() - t0:.1f} s", flush=True)


def run_demo(out_dir: Path) -> Path:
    """Run every stage available and write ``out_dir/index.md`` (and ``index.html``) listing what
    was produced."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with stage("worlds: occupancy, inflation, clearance, sweep paths"):
        maps = compose_suite("world_maps").run(out_dir / "worlds")
    lines = ["# SmellDiffusion demo report", "", "## Worlds (occupancy, inflation, clearance, sweep)", ""]
    lines += [f"- {name}: [{Path(p).name}]({Path(p).relative_to(out_dir)})" for name, p in maps.items()]
    room = load_room("reference_room")
    with stage(f"flow: built-in solver at inlet {', '.join(map(str, DEMO_INLET_SPEEDS))} m/s"):
        flows = [(f"built-in solver, inlet {v} m/s", BuiltinFlow(speed=v).solve(room)) for v in DEMO_INLET_SPEEDS]
        flow_png = plot_flows(flows, room, out_dir / "flow" / "reference_room_flows.png")
    lines += ["", "## Flow (speed and streamlines per inlet setting)", "",
              f"- {room.name}: [{flow_png.name}]({flow_png.relative_to(out_dir)})"]
    domain = DispersionDomain.build(room, flows[1][1])
    with stage(f"dispersion: filament model, {len(gas_catalogue())} gases"):
        planes = {gas: time_averaged_plane(domain, gas, DEMO_SOURCE, FilamentConfig(), AveragingConfig())
                  for gas in tqdm(gas_catalogue(), desc="gases", leave=False)}
    gas_png = plot_gas_planes(planes, {g: np.array(DEMO_SOURCE) for g in planes}, room,
                              out_dir / "dispersion" / "reference_room_gases.png",
                              f"time-averaged filament field, inlet {DEMO_INLET_SPEEDS[1]} m/s, 300 s")
    lines += ["", "## Dispersion (one leak per gas, time-averaged at z = 0.5 m)", "",
              f"- {room.name}: [{gas_png.name}]({gas_png.relative_to(out_dir)})"]
    with stage("sweep, zones, graph, query, routes, execution"):
        lines += _query_and_route(out_dir, room, domain)
    index = out_dir / "index.md"
    index.write_text("\n".join(lines) + "\n")
    write_html(index)
    return out_dir


# Carbon monoxide leaks 1.3 m upstream of the obstacle, off the study's lattice, where the wake
# displaces its sweep peak; the mission's source-term estimate reads past that displacement.
DEMO_SCENE = {"methane": (7.0, 1.2, 0.5), "chlorine": (2.0, 4.8, 0.5), "carbon_monoxide": (2.3, 3.1, 0.5)}
DEMO_QUERY = "the swimming-pool smell"


def _query_and_route(out_dir: Path, room, domain) -> list[str]:
    """The mission (sweep -> zones -> sources -> graph -> query), then A*, gas-guided A* and
    diffusion routes to its goal, each followed in MuJoCo."""
    import json

    from smelldiff.config_files import build_entry
    from smelldiff.eval.route_figures import plot_routes
    from smelldiff.planning.requests import build_planner
    from smelldiff.world.occupancy import PlanningMaps

    mission = build_entry("mission", "default", [f"world={room.name}", "flow.speed=0.5"])
    result = mission.run([{"gas": g, "position": list(p)} for g, p in DEMO_SCENE.items()], DEMO_QUERY,
                         execute=False)
    graph = result.graph
    graph_path = graph.save(out_dir / "graph" / "olfactory_graph.json")
    correction_lines = ["", "## Source estimates (source-term estimation from the whole sweep)", "",
                        f"- second look taken for the requested gas: {'yes' if result.looked else 'no'}; "
                        f"stage times (s): " + ", ".join(f"{k} {v:.1f}" for k, v in result.times.items())]
    for z in graph.zones:
        truth = np.asarray(DEMO_SCENE[z.gas][:2])
        est, post = np.asarray(z.source.estimate[:2]), z.source.posterior
        correction_lines.append(
            f"- {z.gas}: smoothed sweep peak {np.round(z.peak_position, 2).tolist()} m "
            f"({np.linalg.norm(np.asarray(z.peak_position) - truth):.2f} m from the leak); posterior mode "
            f"{np.round(est, 2).tolist()} m ({np.linalg.norm(est - truth):.2f} m), 90 % within "
            f"{post['credible_radius_m']:.2f} m")
    answer = result.answer
    maps = PlanningMaps(room)
    plane = time_averaged_plane(domain, answer["gas"], DEMO_SCENE[answer["gas"]], FilamentConfig(),
                                AveragingConfig()).values
    c = np.clip(plane / max(plane.max(), 1e-12), 0, 1)
    start = room.spawn[:2]
    goal = np.asarray(answer["goal"])
    planners = {label: build_planner(name, {"snap": True})  # conf/planner/
                for label, name in (("A*", "astar"), ("gas A*", "gas_astar"))}
    diffusion = build_planner("diffusion", {"snap": True})  # the default planner
    planners[f"diffusion ({diffusion.model}, {diffusion.sampler}, best of {diffusion.samples})"] = diffusion
    for p in planners.values():
        p.warm_up()
    results = {name: p.plan(maps, start, goal, c) for name, p in planners.items()}
    routes = {name: r.path for name, r in results.items() if r.success}
    png = plot_routes(maps, c, routes, out_dir / "routes" / "query_routes.png",
                      f"{DEMO_QUERY!r} -> {answer['gas']} zone, goal {np.round(goal, 2).tolist()} m",
                      {"goal (source estimate)": goal, "true source": DEMO_SCENE[answer["gas"]]})
    summary = {"query": DEMO_QUERY, "answer": answer,
               "routes": {n: r.to_json() | {"path": None} for n, r in results.items()}}
    (out_dir / "routes" / "query_routes.json").write_text(json.dumps(summary, indent=1, default=float))
    lines = correction_lines + ["", "## Query to route", "",
                                f"- graph: [{graph_path.name}]({graph_path.relative_to(out_dir)})",
             f"- query {DEMO_QUERY!r} -> {answer['gas']} (zone {answer['zone']}), goal {answer['goal']}",
             f"- routes: [{png.name}]({png.relative_to(out_dir)})"]
    for name, r in results.items():
        m = r.metrics
        lines.append(f"  - {name}: {'ok' if r.success else r.reason}" + (
            f", length {m.length:.2f} m, exposure {m.exposure:.3f}, clearance {m.clearance:.2f} m, "
            f"{r.runtime_ms:.1f} ms" if m else ""))
    return lines + _execute(out_dir, room, routes, DEMO_SCENE[answer["gas"]])


def _execute(out_dir: Path, room, routes: dict, source) -> list[str]:
    """Each planned route followed by the MuJoCo base from the spawn (one run, nominal pose)."""
    import json

    from smelldiff.execution import execute_route

    lines = ["", "## Execution (MuJoCo base, pure pursuit, 0.30 m stopping tolerance)", ""]
    summary = {}
    for name, route in routes.items():
        rec = execute_route(room, route, np.asarray(room.spawn, dtype=float))
        arrival = float(np.linalg.norm(rec.final_pose[:2] - np.asarray(source)[:2]))
        summary[name] = rec.summary() | {"arrival_to_source_m": arrival, "wall_s": rec.wall_s}
        lines.append(f"- {name}: {rec.status} after {rec.time_s:.1f} s simulated ({rec.wall_s:.1f} s wall), "
                     f"final pose {np.round(rec.final_pose[:2], 2).tolist()} m, arrival error to the true source "
                     f"{arrival:.2f} m, {len(rec.contacts)} contacts")
    (out_dir / "routes" / "execution.json").write_text(json.dumps(summary, indent=1, default=float))
    return lines
