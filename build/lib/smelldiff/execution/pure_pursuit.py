"""Regulated pure pursuit (Coulter 1992; speed regulated by curvature as in Macenski et al. 2023)
on a polyline route, from the base's ground-truth pose."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def project_on_route(route: np.ndarray, point: np.ndarray) -> tuple[float, float]:
    """(arc length s of the route point nearest ``point``, its distance) for a route (N, 2) m."""
    a, b = route[:-1], route[1:]
    ab = b - a
    den = np.maximum((ab**2).sum(axis=1), 1e-18)
    u = np.clip(((point - a) * ab).sum(axis=1) / den, 0.0, 1.0)
    foot = a + u[:, None] * ab
    d = np.linalg.norm(foot - point, axis=1)
    k = int(np.argmin(d))
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(ab, axis=1))])
    return float(cum[k] + u[k] * np.sqrt(den[k])), float(d[k])


def point_at(route: np.ndarray, s: float) -> np.ndarray:
    """The route point at arc length ``s`` (clamped to the route)."""
    seg = np.linalg.norm(np.diff(route, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = float(np.clip(s, 0.0, cum[-1]))
    return np.array([np.interp(s, cum, route[:, 0]), np.interp(s, cum, route[:, 1])])


@dataclass
class PurePursuit:
    """Commands (v, w) steering the base to a lookahead point ``lookahead`` m ahead along the
    route (of its nearest point, never going back). Curvature k = 2 sin(alpha) / L; speed is
    ``max_speed`` cut so that |v k| <= ``max_yaw_rate``, scaled by (1 + cos turn) / 2 for the largest
    turn of the route within ``corner_ahead`` m (so a base with command lag does not overshoot a
    corner into the obstacle it wraps), and slowed within ``slow_radius`` of the goal;
    a heading error above 90 degrees turns the base in place first (a quadruped can). ``done`` once
    within ``tolerance`` m of the goal (paper: 0.30 m stopping tolerance)."""

    route: np.ndarray
    lookahead: float = 0.5  # m
    tolerance: float = 0.30  # m
    max_speed: float = 0.8  # m/s
    max_yaw_rate: float = 1.5  # rad/s
    slow_radius: float = 1.0  # m
    min_speed: float = 0.1  # m/s while moving
    corner_ahead: float = 1.0  # m of route checked for turns

    def __post_init__(self):
        self.route = np.asarray(self.route, dtype=float)
        if self.route.ndim != 2 or self.route.shape[1] != 2 or len(self.route) < 2:
            raise ValueError(f"route must be (N >= 2, 2) waypoints in m, got shape {self.route.shape}")
        self.progress = 0.0
        seg = np.diff(self.route, axis=0)
        keep = np.linalg.norm(seg, axis=1) > 1e-9
        self._cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(seg, axis=1))])
        self.length = float(self._cum[-1])
        heading = np.arctan2(seg[:, 1], seg[:, 0])
        turn = np.abs((np.diff(heading) + np.pi) % (2 * np.pi) - np.pi)  # at interior vertices
        # a vertex between a real segment and a zero-length one is not a turn
        self._turns = np.where(keep[:-1] & keep[1:], turn, 0.0)
        self._vertex_s = self._cum[1:-1]

    def corner_factor(self, s: float) -> float:
        """(1 + cos turn) / 2 of the sharpest route turn within ``corner_ahead`` m after arc length s."""
        near = (self._vertex_s >= s - 1e-9) & (self._vertex_s <= s + self.corner_ahead)
        turn = float(self._turns[near].max()) if near.any() else 0.0
        return 0.5 * (1.0 + np.cos(turn))

    def __call__(self, pose: np.ndarray) -> tuple[float, float, bool]:
        """(v m/s, w rad/s, done) for the pose (x, y, yaw)."""
        xy, yaw = np.asarray(pose[:2], dtype=float), float(pose[2])
        goal = self.route[-1]
        to_goal = float(np.linalg.norm(goal - xy))
        if to_goal <= self.tolerance:
            return 0.0, 0.0, True
        s, _ = project_on_route(self.route, xy)
        self.progress = max(self.progress, s)
        target = point_at(self.route, self.progress + self.lookahead)
        if np.linalg.norm(target - xy) < 1e-9:
            target = goal
        alpha = float(np.arctan2(target[1] - xy[1], target[0] - xy[0]) - yaw)
        alpha = (alpha + np.pi) % (2 * np.pi) - np.pi
        if abs(alpha) > np.pi / 2:  # turn in place towards the route first
            return 0.0, float(np.sign(alpha) * self.max_yaw_rate), False
        dist = max(float(np.linalg.norm(target - xy)), 1e-9)
        kappa = 2.0 * np.sin(alpha) / dist
        v = self.max_speed * min(1.0, to_goal / self.slow_radius, self.corner_factor(self.progress))
        if abs(kappa) * v > self.max_yaw_rate:
            v = self.max_yaw_rate / abs(kappa)
        v = max(v, self.min_speed)
        return v, float(np.clip(v * kappa, -self.max_yaw_rate, self.max_yaw_rate)), False
