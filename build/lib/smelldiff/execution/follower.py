"""One execution: spawn the base (with settling noise), follow the route with pure pursuit through
the locomotion controller's limits and lag, and record the trajectory, the final pose, every
contact with an obstacle or wall, and how closely the route was tracked."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from smelldiff.execution.arena import BaseSpec, arena_model
from smelldiff.execution.pure_pursuit import PurePursuit, project_on_route
from smelldiff.world.room import Room


@dataclass(frozen=True)
class FollowerConfig:
    """Execution settings. ``spawn_noise`` m and ``spawn_yaw_noise`` rad: the settled spawn pose is
    offset uniformly within a disc of that radius and that yaw range (paper: settled poses differ
    by at most 0.13 m, so a radius of 0.065 m); ``deviation_limit`` m: a run whose distance to
    the route exceeds it is reported as not followed. A turn sharper than the walking limits allow
    (the heading error exceeds 90 degrees, so the follower must stop and turn in place) after the
    base has started along the route is counted and reported."""

    timeout: float = 60.0  # s
    control_rate: float = 50.0  # Hz
    timestep: float = 0.005  # s, physics
    lookahead: float = 0.5  # m
    tolerance: float = 0.30  # m (paper)
    spawn_noise: float = 0.065  # m
    spawn_yaw_noise: float = 0.05  # rad
    deviation_limit: float = 0.30  # m
    base: BaseSpec = field(default_factory=BaseSpec)


@dataclass
class ExecutionRecord:
    """What one run produced: ``trajectory`` (T, 4) [t s, x m, y m, yaw rad] at the control rate."""

    trajectory: np.ndarray
    final_pose: np.ndarray  # (3,) x, y, yaw
    reached: bool  # within the tolerance of the route's end before the timeout
    time_s: float  # simulated time used
    contacts: list  # [(t s, geom name)], first contact per control period
    max_deviation: float  # m, largest distance from the base to the route
    followed: bool  # max_deviation <= deviation_limit
    wall_s: float  # wall-clock seconds of the run
    turns_in_place: int = 0  # turns beyond the walking limits after the start (stop and turn events)

    @property
    def collided(self) -> bool:
        return bool(self.contacts)

    @property
    def status(self) -> str:
        if self.collided:
            return "collision"
        if not self.followed:
            return "route not followed within the deviation limit"
        if self.turns_in_place:
            return f"{'reached' if self.reached else 'timeout'}, {self.turns_in_place} turns sharper than the limits"
        return "reached" if self.reached else "timeout"

    def summary(self) -> dict:
        return {"status": self.status, "reached": self.reached, "collided": self.collided,
                "contacts": len(self.contacts), "first_contact": self.contacts[0][1] if self.contacts else None,
                "time_s": self.time_s, "final_x": float(self.final_pose[0]), "final_y": float(self.final_pose[1]),
                "final_yaw": float(self.final_pose[2]), "max_deviation_m": self.max_deviation,
                "turns_in_place": self.turns_in_place}


def spawn_pose(nominal, config: FollowerConfig, seed: int) -> np.ndarray:
    """The settled spawn pose (x, y, yaw) for ``seed``: the nominal pose plus the settling noise."""
    rng = np.random.default_rng(seed)
    r = config.spawn_noise * np.sqrt(rng.random())
    phi = rng.uniform(0, 2 * np.pi)
    nominal = np.asarray(nominal, dtype=float)
    return nominal + np.array([r * np.cos(phi), r * np.sin(phi), rng.uniform(-1, 1) * config.spawn_yaw_noise])


def execute_route(room: Room, route: np.ndarray, pose: np.ndarray, config: FollowerConfig = FollowerConfig(),
                  model=None) -> ExecutionRecord:
    """Follow ``route`` (N, 2) m from ``pose`` (x, y, yaw) in ``room``'s arena (``model``: a compiled
    arena to reuse). Velocity commands are rate limited by the base's accelerations, then lagged."""
    import mujoco

    route = np.asarray(route, dtype=float)
    t0 = time.perf_counter()
    base = config.base
    model = model if model is not None else arena_model(room, base, config.timestep)
    data = mujoco.MjData(model)
    data.qpos[:3] = pose
    mujoco.mj_forward(model, data)
    if data.ncon:
        names = sorted({mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, int(g)) for c in data.contact[:data.ncon]
                        for g in (c.geom1, c.geom2)} - {"base"})
        raise ValueError(f"spawn pose {np.round(pose, 3).tolist()} overlaps {names}: the base cannot start there")
    base_geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "base")
    pursuit = PurePursuit(route, config.lookahead, config.tolerance, base.max_speed, base.max_yaw_rate)
    dt = 1.0 / config.control_rate
    substeps = max(1, int(round(dt / config.timestep)))
    keep = np.exp(-dt / base.lag)  # first-order lag over one control period
    cmd, lagged = np.zeros(2), np.zeros(2)
    limits = np.array([base.max_accel, base.max_yaw_accel]) * dt
    rows, contacts, reached, deviation = [], [], False, 0.0
    turning, turns = False, 0
    steps = int(np.ceil(config.timeout / dt))
    for k in range(steps + 1):
        x, y, yaw = (float(v) for v in data.qpos[:3])
        rows.append((data.time, x, y, yaw))
        deviation = max(deviation, project_on_route(route, np.array([x, y]))[1])
        v, w, done = pursuit(np.array([x, y, yaw]))
        in_place = v == 0.0 and w != 0.0 and pursuit.progress > config.lookahead
        turns += int(in_place and not turning)
        turning = in_place
        if done:
            reached = True
            break
        if k == steps:
            break
        cmd = cmd + np.clip(np.array([v, w]) - cmd, -limits, limits)
        lagged = keep * lagged + (1 - keep) * cmd
        data.ctrl[:] = (lagged[0] * np.cos(yaw), lagged[0] * np.sin(yaw), lagged[1])
        hit = None
        for _ in range(substeps):
            mujoco.mj_step(model, data)
            for c in data.contact[:data.ncon]:
                if base_geom in (c.geom1, c.geom2) and hit is None:
                    other = c.geom2 if c.geom1 == base_geom else c.geom1
                    hit = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, int(other))
        if hit is not None:
            contacts.append((float(data.time), hit))
    traj = np.array(rows)
    return ExecutionRecord(traj, traj[-1, 1:].copy(), reached, float(traj[-1, 0]), contacts, float(deviation),
                           deviation <= config.deviation_limit, time.perf_counter() - t0, turns)
