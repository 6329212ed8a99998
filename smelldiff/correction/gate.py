"""The peak-local gate and forward matching that the deployed correction model runs.

The gate G(p) = [l_p <= l_max and |u_p| >= u_min] reads two peak-local quantities: the mean flow
u_p within 0.4 m of the observed peak, and the distance l_p from the peak along that flow to the
first obstacle. Forward matching J(p, v) returns the source of the library case at the same inlet
setting whose peak is nearest (equidistant sources within 1e-12 m averaged). The study that fits
them, and the methods compared with them, are in :mod:`smelldiff.eval.correction`.
"""

from __future__ import annotations

import numpy as np

from smelldiff.world.raycast import PAPER_MAX_RANGE, ray_box_distance

FLOW_RADIUS = 0.4  # m: the paper's neighbourhood for the mean flow at a peak
TIE_M = 1e-12


def mean_flow_near(flow, point, radius: float = FLOW_RADIUS) -> list[float]:
    """Mean velocity (m/s) over the fluid cells within ``radius`` of ``point`` (2-D)."""
    centres = flow.grid.cell_centres()
    near = (np.linalg.norm(centres - np.asarray(point[:2])[None, None, :], axis=-1) <= radius) & flow.fluid
    if not near.any():
        return [0.0, 0.0]
    return [float(c) for c in flow.velocity[near].mean(axis=0)]


def ray_distance(points: np.ndarray, flows: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """Exact distance (m) from each point along its flow to the first CAD obstacle (inf: a miss,
    no flow, or beyond the paper's 8 m limit)."""
    out = np.full(len(points), np.inf)
    moving = np.linalg.norm(flows, axis=1) > 1e-12
    if moving.any():
        out[moving] = ray_box_distance(points[moving], flows[moving], boxes, PAPER_MAX_RANGE)
    return out


def gate_decision(ell: np.ndarray, speed: np.ndarray, gate: dict) -> np.ndarray:
    """G(p) = [l_p <= l_max and |u_p| >= u_min] for each peak (``gate``: {"l_max", "u_min"})."""
    return (ell <= gate["l_max"]) & (speed >= gate["u_min"])


def f1(pred: np.ndarray, truth: np.ndarray) -> float:
    """F1 of boolean gate decisions ``pred`` against the displaced cases ``truth`` (both (N,))."""
    tp = float(np.sum(pred & truth))
    return 2 * tp / max(float(np.sum(pred) + np.sum(truth)), 1e-12)


def forward_match(peaks: np.ndarray, inlets: np.ndarray, lib_peaks: np.ndarray, lib_sources: np.ndarray,
                  lib_inlets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sources of the nearest library peaks at the same inlet (ties within 1e-12 m averaged).
    Returns (N, 2) estimates and (N,) tie counts; a query with no library case at its inlet
    keeps its own peak (tie count 0)."""
    est = peaks.astype(float).copy()
    ties = np.zeros(len(peaks), dtype=int)
    for i, (p, v) in enumerate(zip(peaks, inlets, strict=True)):
        same = lib_inlets == v
        if not same.any():
            continue
        dist = np.linalg.norm(lib_peaks[same] - p, axis=1)
        hit = dist <= dist.min() + TIE_M
        est[i] = lib_sources[same][hit].mean(axis=0)
        ties[i] = int(hit.sum())
    return est, ties
