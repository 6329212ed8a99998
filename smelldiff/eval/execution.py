"""``execution`` (paper Table "Matched Gazebo execution results"): the mission per gas in the
execution arena, then the route followed by a quadruped-sized base in MuJoCo.

Per gas, one mission (:class:`smelldiff.mission.mission.Mission`, conf/mission/ with the suite's
overrides): the arena's flow (potential flow from its inlet to its outlet: the wind turns around
the walls instead of blowing through them), the e-nose sweep with a second look where the
requested gas's posterior is wide, source-term estimation per zone, the olfactory graph, the
gas's query and its goal. Then one route per planner from the nominal spawn (the planners snap a
goal inside an inflated obstacle to the nearest free cell: the goal projection), and ``runs``
executions with spawn-noise seeds. Per run: arrival error |x_f - s*| from the final pose to the
true source, and its triangle-inequality decomposition into following |x_f - g|, goal projection
|g - s_hat| and estimation |s_hat - s*| (checked on every run). A run that touches an obstacle is a
collision in the table; one whose tracking error exceeds the follower's limit is reported as not
followed. The planners are compared on paired seeds (mean difference and 95 % t interval).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import stats

from smelldiff.eval.tables import markdown_table, mean_sd, write_csv, write_table
from smelldiff.execution.arena import arena_model
from smelldiff.execution.follower import FollowerConfig, execute_route, spawn_pose
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import load_room

PAPER_RUNS = {"source-estimate error (m)": {"chlorine": 0.16, "ethanol": 0.07, "methane": 0.25},
              "A* arrival error (m)": {"chlorine": 0.41, "ethanol": 0.28, "methane": 0.49},
              "diffusion arrival error (m)": {"chlorine": 0.24, "ethanol": 0.25, "methane": 0.44}}


def paired_interval(a, b, level: float = 0.95) -> tuple[float, float, float]:
    """Mean of a - b and its two-sided t interval over paired samples."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    if len(d) < 2:
        return float(d.mean()), float("nan"), float("nan")
    half = stats.t.ppf(0.5 + level / 2, len(d) - 1) * d.std(ddof=1) / np.sqrt(len(d))
    return float(d.mean()), float(d.mean() - half), float(d.mean() + half)


@dataclass
class ExecutionSuite:
    mission: object  # a Mission (conf/mission/), composed by the suite config with the arena's settings
    sources: dict  # gas -> [x, y, z] m
    queries: dict  # gas -> request text
    planners: dict  # label -> planner (conf/planner/)
    runs: int
    video: bool

    def run(self, out_dir):
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        room = load_room(self.mission.world)
        maps = PlanningMaps(room)
        leaks = [{"gas": g, "position": p} for g, p in self.sources.items()]
        config = FollowerConfig(**(self.mission.follower or {}))  # the deployed follower
        model = arena_model(room, config.base, config.timestep)
        self.planners = {p.name: p for p in self.planners.values()}  # tables say the planners' own names
        for planner in self.planners.values():
            planner.warm_up()
        runs, routes, goals, executed, sweeps, missions = [], {}, {}, {}, {}, {}
        for gas, text in self.queries.items():
            truth = np.asarray(self.sources[gas], dtype=float)[:2]
            result = self.mission.run(leaks, text, execute=False, route=False)
            missions[gas] = result.to_json() | {"route": None}
            sweeps[gas] = result.sweeps[gas] if gas in result.sweeps else None
            if gas == next(iter(self.queries)):
                result.graph.save(out_dir / "olfactory_graph.json")
            answer = result.answer
            if answer["goal"] is None or answer["gas"] != gas:
                runs.append({"gas": gas, "planner": "-", "seed": None, "status": f"query grounded to "
                             f"{answer['gas']!r} ({answer['reason']})"})
                continue
            estimate = np.asarray(answer["goal"], dtype=float)
            goals[gas] = (estimate, truth)
            concentration = sweeps[gas].mean / max(float(sweeps[gas].mean.max()), 1e-12)
            for label, planner in self.planners.items():
                plan = planner.plan(maps, room.spawn[:2], estimate, concentration)
                if not plan.success:
                    runs.append({"gas": gas, "planner": label, "seed": None, "status": f"no route: {plan.reason}"})
                    continue
                routes[gas, label] = plan.path
                goal = plan.path[-1]  # the (projected) planning goal
                for k in range(self.runs):
                    pose = spawn_pose(room.spawn, config, self.mission.seed * 1000 + k)
                    rec = execute_route(room, plan.path, pose, config, model)
                    executed.setdefault((gas, label), rec)
                    xf = rec.final_pose[:2]
                    parts = {"following_m": float(np.linalg.norm(xf - goal)),
                             "projection_m": float(np.linalg.norm(goal - estimate)),
                             "estimation_m": float(np.linalg.norm(estimate - truth))}
                    arrival = float(np.linalg.norm(xf - truth))
                    runs.append({"gas": gas, "planner": label, "seed": self.mission.seed * 1000 + k, **rec.summary(),
                                 "arrival_m": arrival, **parts, "route_length_m": plan.metrics.length,
                                 "decomposition_holds": bool(arrival <= sum(parts.values()) + 1e-9),
                                 "wall_s": rec.wall_s})
        done = [r for r in runs if r.get("seed") is not None]
        write_csv(out_dir / "per_run.csv", [{k: v for k, v in r.items() if k != "wall_s"} for r in runs])
        write_csv(out_dir / "timings.csv", [{"gas": r["gas"], "planner": r["planner"], "seed": r["seed"],
                                             "wall_s": r["wall_s"], "sim_s": r["time_s"]} for r in done])
        write_csv(out_dir / "missions.csv", [
            {"gas": g, "looked_twice": m["looked_twice"], "source_error_m": m["source_error_m"],
             "estimate": m["estimate"]["position"] if m["estimate"] else None,
             "credible_radius_m": (m["estimate"] or {}).get("posterior", {}).get("credible_radius_m"),
             **{f"{k}_s": round(v, 2) for k, v in m["times_s"].items()}} for g, m in missions.items()])
        self._tables(out_dir, done, goals, runs)
        self._figure(out_dir / "top_view.png", maps, {g: s for g, s in sweeps.items() if s is not None}, routes,
                     executed, goals)
        if self.video and executed:
            self._video(out_dir / "run.gif", room, config, next(iter(executed.items())))
        return {"runs": len(done), "collisions": sum(r["collided"] for r in done)}

    def _tables(self, out_dir: Path, done: list, goals: dict, runs: list) -> None:
        gases = list(self.queries)
        paper_rows = [{"quantity": "source-estimate error (m)",
                       **{g: f"{np.linalg.norm(goals[g][0] - goals[g][1]):.3f}" if g in goals else "-"
                          for g in gases}}]
        for label in self.planners:
            paper_rows.append({"quantity": f"{label} arrival error (m)",
                               **{g: mean_sd([r["arrival_m"] for r in done if r["gas"] == g and r["planner"] == label])
                                  for g in gases}})
        write_table(out_dir, paper_rows, ["quantity", *gases], f"Matched execution results in MuJoCo: arrival "
                    f"error from the final pose to the true source, mean ± s.d. over {self.runs} spawn-noise runs "
                    f"per gas and planner; the follower stops within "
                    f"{FollowerConfig(**(self.mission.follower or {})).tolerance} m of the goal.", "tab:runs")
        detail = []
        for g in gases:
            for label in self.planners:
                sel = [r for r in done if r["gas"] == g and r["planner"] == label]
                if not sel:
                    continue
                detail.append({"gas": g, "planner": label, "runs": len(sel),
                               "reached": f"{sum(r['reached'] and not r['collided'] for r in sel)}/{len(sel)}",
                               "collisions": f"{sum(r['collided'] for r in sel)}/{len(sel)}",
                               "not followed":
                                   f"{sum(r['status'].startswith('route not followed') for r in sel)}/{len(sel)}",
                               "timeouts": f"{sum(r['status'].startswith('timeout') for r in sel)}/{len(sel)}",
                               "runs with turns beyond the limits": f"{sum(r['turns_in_place'] > 0 for r in sel)}/"
                                                                    f"{len(sel)}",
                               "arrival (m)": mean_sd([r["arrival_m"] for r in sel]),
                               "following (m)": mean_sd([r["following_m"] for r in sel]),
                               "projection (m)": f"{sel[0]['projection_m']:.3f}",
                               "estimation (m)": f"{sel[0]['estimation_m']:.3f}",
                               "decomposition holds": f"{sum(r['decomposition_holds'] for r in sel)}/{len(sel)}",
                               "route length (m)": f"{sel[0]['route_length_m']:.2f}",
                               "max deviation (m)": mean_sd([r["max_deviation_m"] for r in sel])})
        failed = [r for r in runs if r.get("seed") is None]
        labels = list(self.planners)
        comparison = []
        if len(labels) == 2:
            a, b = labels
            for g in [*gases, "all"]:
                pa = [r for r in done if r["planner"] == a and (g == "all" or r["gas"] == g)]
                pb = [r for r in done if r["planner"] == b and (g == "all" or r["gas"] == g)]
                key = {(r["gas"], r["seed"]): r["arrival_m"] for r in pb}
                pairs = [(r["arrival_m"], key[r["gas"], r["seed"]]) for r in pa if (r["gas"], r["seed"]) in key]
                if pairs:
                    m, lo, hi = paired_interval(*zip(*pairs, strict=True))
                    comparison.append({"gas": g, "pairs": len(pairs), f"{a} - {b} arrival (m)": f"{m:.3f}",
                                       "95% CI": f"[{lo:.3f}, {hi:.3f}]"})
        text = ["# Execution in detail", "", markdown_table(detail, list(detail[0])) if detail else "(no runs)\n"]
        if comparison:
            text += ["", "## Paired planner comparison (same spawn seeds)", "",
                     markdown_table(comparison, list(comparison[0]))]
        if failed:
            text += ["", "## Conditions without runs", ""] + [f"- {r['gas']} / {r['planner']}: {r['status']}"
                                                                for r in failed]
        (out_dir / "detail.md").write_text("\n".join(text) + "\n")
        compared = []
        for row in paper_rows:
            planner = row["quantity"].split(" arrival")[0]
            paper = PAPER_RUNS.get(row["quantity"], PAPER_RUNS.get(f"{planner.split(' (')[0]} arrival error (m)", {}))
            compared.append({"quantity": row["quantity"], **{f"paper {g}": str(paper.get(g, "-")) for g in gases},
                             **{f"ours {g}": row.get(g, "-") for g in gases}})
        (out_dir / "paper_vs_ours.md").write_text(
            "# Execution: paper (Gazebo, one run each) vs ours (MuJoCo, mean ± s.d. over spawn seeds)\n\n"
            + markdown_table(compared, list(compared[0]))
            + "\nThe paper's arena layout, sources and robot model are not published; ours are this suite's "
              "config (conf/suite/execution.yaml, conf/world/arena.yaml).\n")

    @staticmethod
    def _figure(out: Path, maps, sweeps, routes, executed, goals) -> Path:
        import matplotlib.pyplot as plt

        ext = maps.grid.extent
        fig, ax = plt.subplots(figsize=(12, 12 * ext[1] / ext[0] + 0.6), constrained_layout=True)
        extent = (0, ext[0], 0, ext[1])
        plume = sum(m.mean / max(float(m.mean.max()), 1e-12) for m in sweeps.values())
        ax.imshow(np.ma.masked_less_equal(plume, 1e-3), origin="lower", extent=extent, cmap="YlOrRd", alpha=0.8)
        ax.imshow(np.ma.masked_where(~maps.occupancy, maps.occupancy), origin="lower", extent=extent, cmap="Greys",
                  vmin=0, vmax=1.2)
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for i, ((gas, label), route) in enumerate(routes.items()):
            c = colours[i % len(colours)]
            ax.plot(route[:, 0], route[:, 1], "--", color=c, lw=1.2, label=f"{gas}, {label}: planned")
            if (gas, label) in executed:
                tr = executed[gas, label].trajectory
                ax.plot(tr[:, 1], tr[:, 2], "-", color=c, lw=2, label=f"{gas}, {label}: executed")
        for gas, (estimate, truth) in goals.items():
            ax.plot(*truth, "k*", ms=14)
            ax.plot(*estimate, "x", color="tab:blue", ms=10, mew=2)
            ax.annotate(gas, truth, textcoords="offset points", xytext=(6, 6))
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.legend(fontsize=7, loc="upper left", ncol=2)
        ax.set_title("execution arena: plumes (sweep maps), planned and executed routes; * true source, x estimate")
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=100)
        plt.close(fig)
        return out

    @staticmethod
    def _video(out: Path, room, config: FollowerConfig, item, frames: int = 60) -> Path | None:
        """GIF of one run from MuJoCo's offscreen renderer (EGL); skipped with a note when no
        OpenGL context can be made on this machine."""
        try:
            import mujoco
            from PIL import Image

            (gas, label), rec = item
            model = arena_model(room, config.base, config.timestep)
            data = mujoco.MjData(model)
            renderer = mujoco.Renderer(model, 360, 540)
            cam = mujoco.MjvCamera()
            cam.lookat[:] = [room.size[0] / 2, room.size[1] / 2, 0]
            cam.distance, cam.elevation, cam.azimuth = 1.25 * float(room.size[0]), -75.0, 90.0
            images = []
            for row in rec.trajectory[np.linspace(0, len(rec.trajectory) - 1, frames).astype(int)]:
                data.qpos[:3] = row[1:]
                mujoco.mj_forward(model, data)
                renderer.update_scene(data, cam)
                images.append(Image.fromarray(renderer.render()))
            images[0].save(out, save_all=True, append_images=images[1:], duration=100, loop=0)
            return out
        except Exception as err:  # no OpenGL (EGL) on this machine: the run is recorded, the video is not
            out.with_suffix(".txt").write_text(f"video not rendered: {type(err).__name__}: {err}\n")
            return None
