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


# Carbon monoxide leaks 1.3 m upstream of the obstacle, off the study's lattice: the wake displaces its
# sweep peak and the released gate corrects it (the demo's corrected case).
DEMO_SCENE = {"methane": (7.0, 1.2, 0.5), "chlorine": (2.0, 4.8, 0.5), "carbon_monoxide": (2.3, 3.1, 0.5)}
DEMO_QUERY = "the swimming-pool smell"


def _query_and_route(out_dir: Path, room, domain) -> list[str]:
    """Sweep -> zones -> graph -> query -> A*, gas-guided A* and (when released) diffusion routes."""
    import json

    import hydra

    from smelldiff.correction.model import CorrectionModel, released_model_path
    from smelldiff.eval.language import build_scene_graph
    from smelldiff.eval.route_figures import plot_routes
    from smelldiff.graph.grounding import default_grounder
    from smelldiff.planning.requests import planner_config
    from smelldiff.world.occupancy import PlanningMaps

    grounder = default_grounder()
    encoder = grounder.encoder
    model_path = released_model_path(room.name)
    correction = CorrectionModel.load(model_path) if model_path.exists() else None
    graph = build_scene_graph(room.name, 0.5, {g: list(p) for g, p in DEMO_SCENE.items()}, encoder, seed=0,
                              sweep={"speed": 0.5, "sample_rate": 2.0, "spin_up": 60.0}, correction=correction)
    graph_path = graph.save(out_dir / "graph" / "olfactory_graph.json")
    correction_lines = ["", "## Source estimates and the correction gate", ""]
    if correction is None:
        correction_lines.append("- no released correction model for this room: estimates are the raw smoothed peaks")
    else:
        correction_lines.append(f"- gate (calibrated on the {correction.world} study): fires when the ray from the "
                                f"peak along the local flow meets the obstacle within {correction.l_max} m and the "
                                f"flow is at least {correction.u_min} m/s; then forward matching over "
                                f"{len(correction.inlets)} training simulations")
        for z in graph.zones:
            truth = np.asarray(DEMO_SCENE[z.gas][:2])
            raw, est, gate = np.asarray(z.source.raw), np.asarray(z.source.estimate[:2]), z.source.gate
            ray = "no obstacle hit" if gate["l_p"] is None else f"l_p = {gate['l_p']:.2f} m"
            correction_lines.append(
                f"- {z.gas}: raw {np.round(raw, 2).tolist()} m ({np.linalg.norm(raw - truth):.2f} m from the true "
                f"source), {ray}, |u_p| = {gate['u_p']:.2f} m/s, gate {'fires' if gate['fires'] else 'holds'}"
                + (f" -> corrected {np.round(est, 2).tolist()} m ({np.linalg.norm(est - truth):.2f} m)"
                   if gate["fires"] else ""))
    answer = graph.query(DEMO_QUERY, grounder)
    maps = PlanningMaps(room)
    plane = time_averaged_plane(domain, answer["gas"], DEMO_SCENE[answer["gas"]], FilamentConfig(),
                                AveragingConfig()).values
    c = np.clip(plane / max(plane.max(), 1e-12), 0, 1)
    start = room.spawn[:2]
    goal = np.asarray(answer["goal"])
    planners = {label: hydra.utils.instantiate(planner_config(name, {"snap": True}))  # conf/planner/
                for label, name in (("A*", "astar"), ("gas A*", "gas_astar"))}
    diffusion = hydra.utils.instantiate(planner_config("diffusion", {"snap": True}))  # the default planner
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
