import json
import subprocess
import sys
from pathlib import Path

import pytest

from smelldiff.cli import main

ROOT = Path(__file__).resolve().parents[1]


def test_demo_writes_world_pictures(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path / "demo")]) == 0
    pngs = sorted(p.name for p in (tmp_path / "demo" / "worlds").glob("*.png"))
    from smelldiff.world.room import committed_worlds

    assert pngs == sorted(f"{w}_maps.png" for w in committed_worlds())  # every committed world pictured
    assert {"arena_maps.png", "planning_map_maps.png", "reference_room_maps.png"} <= set(pngs)
    assert all((tmp_path / "demo" / "worlds" / p).stat().st_size > 10_000 for p in pngs)
    assert "demo report written to" in capsys.readouterr().out
    page = (tmp_path / "demo" / "index.html").read_text()
    figures = (tmp_path / "demo" / "index.md").read_text().count(".png)")
    assert page.count('src="data:image/png;base64,') == figures > 0  # every figure embedded
    execution = json.loads((tmp_path / "demo" / "routes" / "execution.json").read_text())
    assert execution and all(run["status"] != "collision" for run in execution.values())
    assert "posterior mode" in (tmp_path / "demo" / "index.md").read_text()  # the mission's source estimates


def test_eval_entry_point_runs_a_suite(tmp_path):
    out = tmp_path / "maps"
    proc = subprocess.run(
        [sys.executable, "eval.py", "suite=world_maps", "suite.worlds=[reference_room]", f"out_dir={out}",
         f"hydra.run.dir={tmp_path / 'run'}"],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert (out / "reference_room_maps.png").exists() and (out / "config.yaml").exists()


def test_eval_multirun_writes_one_folder_per_job(tmp_path):
    out = tmp_path / "mr"
    proc = subprocess.run(
        [sys.executable, "eval.py", "-m", "suite=world_maps", "suite.worlds=[reference_room]",
         "suite.lane_spacing=0.4,0.6", f"out_dir={out}", f"hydra.sweep.dir={tmp_path / 'sweep'}"],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    for job, spacing in ((0, "0.4"), (1, "0.6")):
        assert (out / f"job_{job}" / "reference_room_maps.png").exists()
        assert f"suite.lane_spacing={spacing}" in (out / f"job_{job}" / "overrides.txt").read_text()


def test_the_command_offers_every_sampling_backend():
    from smelldiff.cli import BACKENDS
    from smelldiff.planning.diffusion import BACKENDS as PLANNER_BACKENDS

    assert BACKENDS == PLANNER_BACKENDS


def test_plan_diffusion_with_either_backend(capsys):
    import numpy as np

    from smelldiff.world import PlanningMaps, load_room, path_valid

    routes = {}
    for backend in ("openvino", "torch"):
        code = main(["plan", "--world", "planning_map", "--start", "1", "1", "--goal", "9", "5", "--planner",
                     "diffusion", "--model", "v3", "--samples", "3", "--seed", "2", "--backend", backend,
                     "--guidance-config", "paper", "--json"])
        result = json.loads(capsys.readouterr().out)
        assert code == 0 and result["success"], result
        assert result["model"] == "v3" and result["architecture"] == "v3" and result["backend"].startswith(backend)
        assert result["guidance_settings"]["activation"] == 0.9  # the paper's guidance, told apart by its settings
        routes[backend] = result
    maps = PlanningMaps(load_room("planning_map"))
    assert path_valid(maps.inflated, maps.grid.resolution, np.array(routes["openvino"]["path"]))
    raw = {k: r["raw_path"] for k, r in routes.items()}
    assert np.abs(np.array(raw["openvino"]) - np.array(raw["torch"])).max() < 0.01  # m


def test_bad_diffusion_planner_input_is_a_named_error(capsys):
    base = ["plan", "--world", "planning_map", "--start", "1", "1", "--goal", "9", "5", "--planner", "diffusion"]
    for extra, message in ((["--samples", "0"], "samples must be between 1 and"),
                           (["--samples", "100000"], "samples must be between 1 and"),
                           (["--guidance", "-5"], "guidance scale must be a finite number >= 0"),
                           (["--guidance", "nan"], "guidance scale must be a finite number >= 0"),
                           (["--model", "v9"], "a released checkpoint needs metadata.json"),
                           (["--eta", "5"], "eta must be in [0, 1]"),
                           (["--eta", "-1"], "eta must be in [0, 1]"),
                           (["--ddim-steps", "1000"], "ddim_steps must be between 1 and the v4_c128 release's 64")):
        assert main(base + extra) == 2, extra
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, (extra, err)
    astar = base[:-1] + ["astar", "--samples", "5", "--eta", "0.5"]  # diffusion options are not silently dropped
    assert main(astar) == 2
    assert "--planner astar takes no diffusion options (given: eta, samples)" in capsys.readouterr().err
    fast = base[:-1] + ["diffusion_fast", "--samples", "2", "--json"]  # a diffusion config of another name
    assert main(fast) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["sampler"] == "DDPM-4" and result["samples"] == 2 and result["model"] == "v4_c128"


def test_config_names_do_not_leave_their_group(capsys):
    plan = ["plan", "--world", "planning_map", "--start", "1", "1", "--goal", "9", "5"]
    for args, message in ((plan + ["--planner", "../guidance/paper"], "unknown planner config '../guidance/paper'"),
                          (plan + ["--planner", "diffusion", "--guidance-config", "../planner/astar"],
                           "unknown guidance config '../planner/astar'"),
                          (plan + ["--planner", "diffusion", "--guidance-config", "bogus"],
                           "unknown guidance config 'bogus'; known: ['none', 'paper'"),
                          (["ground", "methane", "--grounding", "../encoder/minilm"],
                           "unknown grounding config '../encoder/minilm'; known: ['default', 'paper']")):
        assert main(args) == 2, args
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, (args, err)


@pytest.mark.parametrize("seed", ["abc", "-3", "1.5"])
def test_a_seed_that_is_not_a_whole_number_is_refused_before_any_output(tmp_path, seed):
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "eval.py", "suite=world_maps", f"seed={seed}", f"out_dir={out}",
                           f"hydra.run.dir={tmp_path / 'hydra'}"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 2 and "seed must be a whole number >= 0" in proc.stderr and not out.exists()
    assert "Traceback" not in proc.stderr


def test_multirun_on_the_local_parallel_launcher_and_slurm_config(tmp_path):
    from hydra import compose, initialize_config_dir

    out = tmp_path / "mr"
    proc = subprocess.run(
        [sys.executable, "eval.py", "-m", "hydra/launcher=local", "suite=world_maps", "suite.worlds=[reference_room]",
         "suite.lane_spacing=0.4,0.6", f"out_dir={out}", f"hydra.sweep.dir={tmp_path / 'sweep'}"],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "Joblib.Parallel" in proc.stdout + proc.stderr  # the joblib launcher ran the jobs
    for job, spacing in ((0, "0.4"), (1, "0.6")):
        assert f"suite.lane_spacing={spacing}" in (out / f"job_{job}" / "overrides.txt").read_text()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("eval", overrides=["hydra/launcher=slurm", "hydra.launcher.partition=gpu"],
                      return_hydra_config=True)
    assert cfg.hydra.launcher._target_.endswith("SlurmLauncher") and cfg.hydra.launcher.partition == "gpu"


@pytest.mark.parametrize("launcher, trace", [("ray_local", "Ray Launcher is launching 2 jobs"),
                                             ("submitit_local", "Submitit 'local' sweep output dir")])
def test_a_two_job_multirun_runs_on_ray_and_on_submitit(tmp_path, launcher, trace):
    # ray_local starts a Ray instance on this machine; submitit_local is submitit's local executor
    out, sweep = tmp_path / "mr", tmp_path / "sweep"
    proc = subprocess.run(
        [sys.executable, "eval.py", "-m", f"hydra/launcher={launcher}", "suite=world_maps",
         "suite.worlds=[reference_room]", "suite.lane_spacing=0.4,0.6", f"out_dir={out}", f"hydra.sweep.dir={sweep}"],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert trace in proc.stdout + proc.stderr
    for job, spacing in ((0, "0.4"), (1, "0.6")):
        assert f"suite.lane_spacing={spacing}" in (out / f"job_{job}" / "overrides.txt").read_text()
        png = (out / f"job_{job}" / "reference_room_maps.png").read_bytes()
        assert png.startswith(b"\x89PNG") and png.endswith(b"IEND\xaeB`\x82")
    maps = [(out / f"job_{j}" / "reference_room_maps.png").read_bytes() for j in (0, 1)]
    assert maps[0] != maps[1]  # each job ran its own lane spacing
    if launcher == "submitit_local":
        assert len([p for p in (sweep / ".submitit").iterdir() if p.name.isdigit()]) == 2  # two submitit jobs


def test_ray_launcher_config_composes_over_the_plugins_own_node():
    # conf/hydra/launcher/ray_cluster.yaml extends the plugin's `ray` config: it composes only with the plugin
    from hydra import compose, initialize_config_dir

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("eval", overrides=["hydra/launcher=ray_cluster", "hydra.launcher.ray.init.address=head:6379"],
                      return_hydra_config=True)
        assert cfg.hydra.launcher._target_.endswith("RayLauncher") and cfg.hydra.launcher.ray.remote.num_cpus == 8
        assert cfg.hydra.launcher.ray.init.address == "head:6379"


def test_hostile_inputs_are_named_errors_with_exit_2(tmp_path, capsys):
    big = tmp_path / "big.yaml"
    big.write_text("name: big\nsize: [10000.0, 10000.0, 3.0]\nresolution: 0.1\n")
    cases = [(["plan", "--world", str(big), "--start", "1", "1", "--goal", "9", "5"], "more than the limit"),
             (["validate", "plume", "--wind", "1e-4"], "wind must be between"),
             (["validate", "plume", "--wind", "1", "--gamma", "inf"], "gamma must be between"),
             (["validate", "cavity", "--re", "nan"], "Reynolds number must be a finite number"),
             (["validate", "cavity", "--re", "1e9"], "Reynolds number must be a finite number"),
             (["validate", "cavity", "--re", "1e-300"], "Reynolds number must be a finite number in [0.01")]
    base = (ROOT / "conf" / "world" / "planning_map.yaml").read_text()
    levels = "abcdefgh"  # eight levels of ten aliases each: under 500 bytes, 1e8 list items expanded
    bomb = ("name: bomb\nsize: [10.0, 6.0, 3.0]\nresolution: 0.1\na: &a [x, x, x, x, x, x, x, x, x, x]\n"
            + "".join(f"{b}: &{b} [{', '.join([f'*{a}'] * 10)}]\n" for a, b in zip(levels, levels[1:], strict=False))
            + "obstacles: [*h]\n")
    worlds = {"list_resolution.yaml": (base.replace("resolution: 0.1", "resolution: [0.1]"),
                                       "resolution: expected one finite number, got [0.1]"),
              "number_obstacles.yaml": ("name: n\nsize: [10.0, 6.0, 3.0]\nresolution: 0.1\nobstacles: 5\n",
                                        "obstacles: expected a list of entries, got 5"),
              "bomb.yaml": (bomb, "nodes through its aliases, more than the 1000000 allowed")}
    for name, (text, message) in worlds.items():
        (tmp_path / name).write_text(text)
        cases.append((["plan", "--world", str(tmp_path / name), "--start", "1", "1", "--goal", "9", "5"], message))
    (tmp_path / "deep.json").write_text("[" * 100_000 + "]" * 100_000)
    cases += [(["query", str(tmp_path / "deep.json"), "methane"], "JSON nested too deeply to be a graph file"),
              (["query", str(tmp_path), "methane"], "is not a regular file (a folder or a device)"),
              (["plan", "--world", "planning_map", "--start", "1", "1", "--goal", "9", "5", "--planner", "gas_astar",
                "--field", str(tmp_path / "bomb.yaml")], "not a readable field file (not an .npz archive")]
    for argv, message in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, (argv, err)


def test_graph_files_that_would_give_wrong_goals_are_refused(tmp_path, capsys):
    from smelldiff.graph.encoders import MiniLMEncoder
    from smelldiff.mission.peak_graph import peak_scene_graph

    encoder = MiniLMEncoder()
    graph = peak_scene_graph("reference_room", 0.5, {"chlorine": [2.0, 4.8, 0.5]}, encoder, seed=0,
                             sweep={"speed": 1.0, "sample_rate": 2.0, "spin_up": 20.0}, lane_spacing=1.0)
    good = graph.save(tmp_path / "g.json")
    data = json.loads(good.read_text())
    assert main(["query", str(good), "the swimming-pool smell", "--json"]) == 0
    capsys.readouterr()
    for name, change, message in (
            ("scaled", lambda z: z.__setitem__("embedding", [1000 * v for v in z["embedding"]]), "has norm 1000"),
            ("abc", lambda z: z["source"].__setitem__("estimate", "abc"), "must be 2 or 3 finite numbers"),
            ("outside", lambda z: z["source"].__setitem__("estimate", [50.0, 2.0]), "lies outside the room")):
        bad = json.loads(json.dumps(data))
        change(bad["zones"][0])
        path = tmp_path / f"{name}.json"
        path.write_text(json.dumps(bad))
        assert main(["query", str(path), "the swimming-pool smell"]) == 2
        assert message in capsys.readouterr().err
    assert main(["query", str(good), "\udcff\udcfe"]) == 2  # undecodable bytes from the shell
    assert "is not valid UTF-8" in capsys.readouterr().err
