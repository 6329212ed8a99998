"""The MuJoCo base following routes: arrival within tolerance, contacts reported as collisions,
routes sharper than the base's limits reported, and the arrival decomposition on every run."""

import csv

import numpy as np
import pytest

from smelldiff.execution import FollowerConfig, execute_route
from smelldiff.execution.follower import spawn_pose
from smelldiff.world import load_room

pytest.importorskip("mujoco")


@pytest.fixture(scope="module")
def arena():
    return load_room("arena")


def test_straight_run_reaches_the_goal_within_tolerance(arena):
    route = np.array([[2.0, 2.0], [5.0, 2.0], [5.0, 8.0]])
    rec = execute_route(arena, route, np.array([2.0, 2.0, 0.0]))
    assert rec.status == "reached" and not rec.collided
    assert np.linalg.norm(rec.final_pose[:2] - route[-1]) <= FollowerConfig().tolerance + 1e-9
    assert rec.trajectory.shape[1] == 4 and np.all(np.diff(rec.trajectory[:, 0]) > 0)
    speeds = np.linalg.norm(np.diff(rec.trajectory[:, 1:3], axis=0), axis=1) / np.diff(rec.trajectory[:, 0])
    assert speeds.max() <= FollowerConfig().base.max_speed * 1.05  # the locomotion limits hold


def test_a_route_through_a_wall_is_a_collision(arena):
    route = np.array([[2.0, 2.0], [9.0, 2.0]])  # through the wall at x 6-7 m
    rec = execute_route(arena, route, np.array([2.0, 2.0, 0.0]), FollowerConfig(timeout=20.0))
    assert rec.collided and rec.status == "collision" and rec.contacts[0][1] == "obstacle_0"
    assert rec.final_pose[0] < 6.0 - 0.2  # the wall stopped the base


def test_a_turn_sharper_than_the_limits_is_reported(arena):
    # a zig-zag of 0.8 m amplitude every 0.375 m: the base has to stop and turn in place
    route = np.column_stack([np.linspace(2.0, 5.0, 9), np.tile([13.0, 13.8], 5)[:9]])
    rec = execute_route(arena, route, np.array([2.0, 13.0, 0.0]), FollowerConfig(timeout=30.0))
    assert rec.turns_in_place > 0 and "turns sharper than the limits" in rec.status
    smooth = execute_route(arena, np.array([[2.0, 13.0], [5.0, 13.0], [7.0, 14.0]]), np.array([2.0, 13.0, 0.0]))
    assert smooth.turns_in_place == 0 and smooth.status == "reached"


def test_spawn_noise_stays_within_the_settling_spread():
    cfg = FollowerConfig()
    poses = np.array([spawn_pose([2.0, 2.0, 0.0], cfg, s) for s in range(200)])
    assert np.linalg.norm(poses[:, :2] - [2.0, 2.0], axis=1).max() <= cfg.spawn_noise
    assert np.abs(poses[:, 2]).max() <= cfg.spawn_yaw_noise
    d = np.linalg.norm(poses[:, None, :2] - poses[None, :, :2], axis=-1)
    assert d.max() <= 0.13  # paper: settled poses within 0.13 m
    np.testing.assert_array_equal(spawn_pose([2, 2, 0], cfg, 7), spawn_pose([2, 2, 0], cfg, 7))


def test_a_spawn_inside_an_obstacle_is_refused(arena):
    with pytest.raises(ValueError, match="spawn pose .* overlaps"):
        execute_route(arena, np.array([[6.5, 5.0], [8.0, 5.0]]), np.array([6.5, 5.0, 0.0]))


@pytest.mark.slow  # two minutes of MuJoCo runs on 2 cores: make test-all
def test_execution_suite_decomposition_holds_on_every_run(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    out = tmp_path / "ex"
    proc = subprocess.run([sys.executable, "eval.py", "suite=execution", f"out_dir={out}",
                           f"hydra.run.dir={tmp_path / 'hydra'}", "suite.runs=2", "suite.video=false",
                           "~suite.queries.methane", "suite.planners.diffusion.model=v3",
                           "+suite.planners.diffusion.samples=2"],
                          cwd=root, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = list(csv.DictReader((out / "per_run.csv").open()))
    done = [r for r in rows if r["seed"]]
    assert len(done) == 2 * 2 * 2  # two gases, two planners, two runs
    for r in done:
        parts = sum(float(r[k]) for k in ("following_m", "projection_m", "estimation_m"))
        assert float(r["arrival_m"]) <= parts + 1e-9 and r["decomposition_holds"] == "True"
        if r["collided"] == "True":
            assert r["status"] == "collision"
    table = (out / "table.md").read_text()
    assert "A* arrival error" in table and "diffusion arrival error" in table
    assert (out / "top_view.png").exists() and (out / "paper_vs_ours.md").exists()
