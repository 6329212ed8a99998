"""Execution: a quadruped-sized base in MuJoCo follows a planned route (pure pursuit on simulator
ground-truth pose) and reports its arrival, contacts and tracking.

MuJoCo picks its OpenGL platform when it is first imported; offscreen rendering on a machine with
no display needs EGL, so ``MUJOCO_GL`` defaults to ``egl`` here (a value set by the user wins)."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from smelldiff.execution.arena import BaseSpec, arena_model
from smelldiff.execution.follower import ExecutionRecord, FollowerConfig, execute_route
from smelldiff.execution.pure_pursuit import PurePursuit

__all__ = ["BaseSpec", "ExecutionRecord", "FollowerConfig", "PurePursuit", "arena_model", "execute_route"]
