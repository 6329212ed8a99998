"""The ``smelldiff`` command."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

# smelldiff.planning.diffusion.BACKENDS, spelled out so that parsing the command line does not import torch
BACKENDS = ("auto", "torch", "compile", "onnx", "openvino", "openvino_bf16")


def _demo(args: argparse.Namespace) -> int:
    from smelldiff.eval.demo import run_demo
    from smelldiff.output_dirs import replaced_folder

    out = Path(args.out)
    with replaced_folder(out, "--out", "smelldiff demo") as partial:  # never mixes old and new files
        run_demo(partial)
    print(f"demo report written to {out}")
    return 0


def _plan(args: argparse.Namespace) -> int:
    from smelldiff.planning.requests import plan_request, planner_config

    given = {k: v for k, v in {"model": args.model, "samples": args.samples, "guidance.scale": args.guidance,
                               "ddim_steps": args.ddim_steps, "eta": args.eta, "seed": args.seed,
                               "backend": args.backend}.items() if v is not None}
    diffusion = planner_config(args.planner)["_target_"].endswith(".DiffusionPlanner")
    if not diffusion and (given or args.guidance_config is not None):
        options = sorted(given) + (["guidance_config"] if args.guidance_config is not None else [])
        raise ValueError(f"--planner {args.planner} takes no diffusion options (given: {', '.join(options)}); "
                         "use --planner diffusion or diffusion_fast")
    result = plan_request(args.world, args.start, args.goal, args.planner, args.field, given if diffusion else {},
                          args.guidance_config if diffusion else None)
    if args.json:
        print(json.dumps(result.to_json()))
    else:
        state = "ok" if result.success else f"failed: {result.reason}"
        m = result.metrics
        print(f"{result.planner}: {state}" + (
            f"; length {m.length:.3f} m, exposure {m.exposure:.4f}, clearance {m.clearance:.3f} m, "
            f"{result.runtime_ms:.3f} ms" if m else ""))
    return 0 if result.success else 1


def _leak(tokens: list[str]) -> dict:
    """``GAS X Y [Z] [rate=R]`` -> {gas, position, rate} (checked by the mission)."""
    gas, *rest = tokens
    rates = [t for t in rest if t.startswith("rate=")]
    values = [t for t in rest if not t.startswith("rate=")]
    try:
        position = [float(v) for v in values]
        rate = float(rates[-1][5:]) if rates else 1.0
    except ValueError:
        raise ValueError(f"--leak {' '.join(tokens)}: expected GAS X Y [Z] [rate=R] with numbers") from None
    return {"gas": gas, "position": position, "rate": rate}


def _mission(args: argparse.Namespace) -> int:
    from smelldiff.config_files import build_entry

    overrides = [f"world={args.world}", f"flow.speed={args.speed}", f"seed={args.seed}"] + list(args.override)
    if args.planner is not None:
        overrides.append(f"planner={args.planner}")
    mission = build_entry("mission", args.config, overrides)
    leaks = [_leak(tokens) for tokens in args.leak]
    result = mission.run(leaks, args.request, execute=args.execute, progress=not args.json)
    out = result.to_json()
    if args.json:
        print(json.dumps(out, default=float))
    else:
        state = "no goal" if out["goal"] is None else f"goal {[round(v, 2) for v in out['goal']]}"
        print(f"{args.request!r} -> {out['gas']} ({out['reason']}); {state}"
              + ("" if out["source_error_m"] is None else f", {out['source_error_m']:.2f} m from the leak")
              + ("" if "execution" not in out else f"; arrival error {out['execution']['arrival_error_m']:.2f} m"))
    return 0


def _locate(args: argparse.Namespace) -> int:
    from smelldiff.dispersion.domain import DispersionDomain
    from smelldiff.flow.field import load_flow
    from smelldiff.mission.mission import locate
    from smelldiff.sensing.sweep_map import load_sweep_map
    from smelldiff.world.room import load_room

    room = load_room(args.world)
    sweep, flow = load_sweep_map(args.sweep), load_flow(args.flow)
    for name, grid in (("sweep map", sweep.grid), ("flow field", flow.grid.planar() if flow.ndim == 3 else flow.grid)):
        if grid.shape != room.grid2d.shape or abs(grid.resolution - room.resolution) > 1e-12:
            raise ValueError(f"{name} grid {grid.shape} at {grid.resolution} m does not match world {room.name!r} "
                             f"({room.grid2d.shape} at {room.resolution} m)")
    posteriors = locate(sweep, DispersionDomain.build(room, flow))
    out = {"gas": sweep.gas, "sources": [p.summary() for p in posteriors]}
    if args.json:
        print(json.dumps(out))
    else:
        for p in out["sources"] or [{"mode": None}]:
            print(f"{sweep.gas}: " + ("no zone above the detection floor" if p["mode"] is None else
                                      f"source at {[round(v, 2) for v in p['mode']]} m, {p['credible']:.0%} "
                                      f"within {p['credible_radius_m']:.2f} m"))
    return 0


def _validate(args: argparse.Namespace) -> int:
    if args.case == "cavity":
        from smelldiff.flow.cavity import cavity_centreline

        out = cavity_centreline(args.re, args.n)
    else:
        from smelldiff.dispersion.plume_validation import plume_widths

        out = plume_widths(args.wind, args.gamma, seed=args.seed)
    if args.json:
        print(json.dumps(out))
    else:
        for key, value in out.items():
            print(f"{key}: {value}")
    return 0


def _encoder(args: argparse.Namespace):
    from smelldiff.graph.encoders import build_encoder

    kwargs = {"pretrained": args.clip_checkpoint} if args.encoder == "clip" else {}
    return build_encoder(args.encoder, **kwargs)


def _grounder(args: argparse.Namespace):
    from smelldiff.graph.grounding import Grounder, grounding_config

    config = grounding_config(args.grounding)
    if args.encoder is None:
        args.encoder = config.encoder
    return Grounder(_encoder(args), config)


def _query(args: argparse.Namespace) -> int:
    from smelldiff.graph.olfactory_graph import load_graph

    graph = load_graph(args.graph)
    if args.encoder is None:
        args.encoder = graph.encoder["name"]
    out = graph.query(args.text, _grounder(args))
    keys = ("gas", "zone", "goal", "score", "absent", "accepted", "reason", "where", "zones", "relations")
    print(json.dumps({k: out[k] for k in keys})
          if args.json else f"{out['gas']}: goal {out['goal']} ({out['reason']})")
    return 0


def _ground(args: argparse.Namespace) -> int:
    out = [{"query": a.query, "gas": a.gas, "accepted": a.accepted, "named": a.named, "reason": a.reason,
            "ranking": [{"gas": g, "score": s} for g, s in a.ranking], "probability": a.probability,
            "outside": a.outside}
           for a in _grounder(args).ground_many(args.queries)]
    if args.json:
        print(json.dumps(out))
    else:
        for item in out:
            print(f"{item['query']!r}: {item['gas']} ({item['reason']})")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="smelldiff", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="run the embedded default end to end and write a report folder")
    demo.add_argument("--out", default="results/demo", help="report folder (default: results/demo)")
    demo.set_defaults(func=_demo)
    plan = sub.add_parser("plan", help="plan one route and print its metrics")
    plan.add_argument("--world", required=True, help="committed world name or world YAML path")
    plan.add_argument("--start", nargs=2, type=float, required=True, metavar=("X", "Y"), help="m")
    plan.add_argument("--goal", nargs=2, type=float, required=True, metavar=("X", "Y"), help="m")
    plan.add_argument("--planner", default="astar",
                      help="planner config in conf/planner (astar, gas_astar, diffusion, diffusion_fast)")
    plan.add_argument("--model", default=None,
                      help="diffusion: released checkpoint (v1, v3, v4, v4_c128, ...) or a folder")
    plan.add_argument("--samples", type=int, default=None, help="diffusion: proposals N (best-of-N)")
    plan.add_argument("--guidance", type=float, default=None, help="diffusion: clearance guidance scale")
    plan.add_argument("--guidance-config", default=None,
                      help="diffusion: a conf/guidance option (segments_refined, segments_tight, paper, none, ...)")
    plan.add_argument("--ddim-steps", type=int, default=None,
                      help="diffusion: evenly spaced sampling steps (default: the planner config's)")
    plan.add_argument("--eta", type=float, default=None,
                      help="diffusion: DDIM noise on those steps, 0 deterministic, 1 ancestral DDPM")
    plan.add_argument("--seed", type=int, default=None, help="diffusion: sampling seed")
    plan.add_argument("--backend", choices=BACKENDS, default=None,
                      help="diffusion: sampling backend (default: the planner config's)")
    plan.add_argument("--field", default=None, help="saved concentration field (.npz); default zero")
    plan.add_argument("--json", action="store_true", help="print the result as JSON")
    plan.set_defaults(func=_plan)
    query = sub.add_parser("query", help="ground a request to a zone of an olfactory graph")
    query.add_argument("graph", help="olfactory graph JSON")
    query.add_argument("text", help="the request, e.g. 'the swimming-pool smell'")
    query.add_argument("--encoder", default=None,
                       help="default: the graph's encoder")
    query.add_argument("--clip-checkpoint", default=None, help="local open_clip checkpoint (clip encoder)")
    query.add_argument("--grounding", default="default", help="grounding config in conf/grounding (default, paper)")
    query.add_argument("--json", action="store_true")
    query.set_defaults(func=_query)
    ground = sub.add_parser("ground", help="rank the gas catalogue (plus air) for one or more requests")
    ground.add_argument("queries", nargs="+")
    ground.add_argument("--encoder", default=None, help="conf/encoder/ name; default: conf/grounding/default.yaml")
    ground.add_argument("--clip-checkpoint", default=None, help="local open_clip checkpoint (clip encoder)")
    ground.add_argument("--grounding", default="default", help="grounding config in conf/grounding (default, paper)")
    ground.add_argument("--json", action="store_true")
    ground.set_defaults(func=_ground)
    mission = sub.add_parser("mission", help="send the robot to the leak a request names, sweep to arrival")
    mission.add_argument("--world", required=True, help="committed world name or world YAML path (inlets, outlets)")
    mission.add_argument("--leak", nargs="+", action="append", required=True, metavar="GAS X Y [Z] [rate=R]",
                         help="a leak: gas name, position in m (z defaults to 0.5 m) and release relative to the "
                              "filament model's (default 1); repeat for more")
    mission.add_argument("--speed", type=float, default=0.5, help="inlet speed, m/s")
    mission.add_argument("--request", required=True, help="what to find, e.g. 'the swimming-pool smell'")
    mission.add_argument("--planner", default=None,
                         help="conf/planner/ entry (astar, gas_astar, diffusion, diffusion_fast)")
    mission.add_argument("--seed", type=int, default=0)
    mission.add_argument("--execute", action="store_true", help="follow the route in MuJoCo")
    mission.add_argument("--config", default="default", help="conf/mission/ entry")
    mission.add_argument("--override", nargs="*", default=[], metavar="KEY=VALUE",
                         help="mission config overrides, e.g. flow=potential localise.estimator=smoothed_peak "
                              "follower.timeout=90")
    mission.add_argument("--json", action="store_true")
    mission.set_defaults(func=_mission)
    locate = sub.add_parser("locate", help="the source posterior of every zone of a saved sweep map")
    locate.add_argument("--world", required=True, help="committed world name or world YAML path")
    locate.add_argument("--sweep", required=True, help="saved sweep map (.npz)")
    locate.add_argument("--flow", required=True, help="saved flow field (.npz), ours or another tool's converted")
    locate.add_argument("--json", action="store_true")
    locate.set_defaults(func=_locate)
    validate = sub.add_parser("validate", help="validation against published or analytical references")
    vsub = validate.add_subparsers(dest="case", required=True)
    cavity = vsub.add_parser("cavity", help="lid-driven cavity vs Ghia, Ghia & Shin (1982)")
    cavity.add_argument("--re", type=float, default=100.0, help="Reynolds number (lid speed 1, side 1)")
    cavity.add_argument("--n", type=int, default=128, help="cells per side (even)")
    cavity.add_argument("--json", action="store_true")
    cavity.set_defaults(func=_validate)
    plume = vsub.add_parser("plume", help="filament plume widths vs the model's analytical spreading")
    plume.add_argument("--wind", type=float, required=True, help="uniform wind speed, m/s")
    plume.add_argument("--gamma", type=float, default=1e-3, help="filament growth rate, m^2/s")
    plume.add_argument("--seed", type=int, default=0)
    plume.add_argument("--json", action="store_true")
    plume.set_defaults(func=_validate)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")  # the command writes figures to files; the package never picks a backend
    from hydra.errors import InstantiationException

    from smelldiff.flow.navier_stokes import FlowSolverError

    try:
        return args.func(args)
    except InstantiationException as err:  # a config's object refused its input: report that error
        print(f"smelldiff {args.command}: error: {one_line(err.__cause__ or err)}", file=sys.stderr)
        return 2
    except (ValueError, KeyError, OSError, UnicodeError, FlowSolverError) as err:  # OSError names its path
        print(f"smelldiff {args.command}: error: {one_line(err)}", file=sys.stderr)
        return 2


def one_line(err: BaseException) -> str:
    """An error's message on one line (a YAML parser's, for one, spans several)."""
    return " ".join(str(err).split())


if __name__ == "__main__":
    sys.exit(main())
