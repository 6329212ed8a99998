"""Exact ray - box intersection (slab method) against the room's CAD boxes."""

from __future__ import annotations

import numpy as np

PAPER_MAX_RANGE = 8.0  # m; the paper's ray search limit for the peak-local gate


def ray_box_distance(
    origins: np.ndarray, directions: np.ndarray, boxes: np.ndarray, max_range: float = PAPER_MAX_RANGE
) -> np.ndarray:
    """Distance along each ray to the first box it meets, or ``inf``.

    Parameters
    ----------
    origins
        (N, d) ray origins in m (d = 2 for footprints, 3 for boxes).
    directions
        (N, d) ray directions (any non-zero length; normalised here).
    boxes
        (M, 2, d) min/max corners in m (closed boxes).
    max_range
        Hits farther than this (m) count as misses.

    Returns
    -------
    np.ndarray
        (N,) distance in m; 0 for an origin inside or on a box; ``inf`` for a miss.
    """
    origins = np.atleast_2d(np.asarray(origins, dtype=float))
    directions = np.atleast_2d(np.asarray(directions, dtype=float))
    boxes = np.asarray(boxes, dtype=float).reshape(-1, 2, origins.shape[-1])
    norms = np.linalg.norm(directions, axis=-1, keepdims=True)
    if np.any(norms == 0):
        raise ValueError("ray directions must be non-zero")
    if len(boxes) == 0:
        return np.full(len(origins), np.inf)
    dirs = directions / norms
    o = origins[:, None, :]  # (N, 1, d)
    dvec = dirs[:, None, :]
    lo, hi = boxes[None, :, 0, :], boxes[None, :, 1, :]  # (1, M, d)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t1 = (lo - o) / dvec
        t2 = (hi - o) / dvec
    # A direction component that leaves its coordinate unchanged in floating point over the whole
    # range is parallel (a ray starting on a face would otherwise be counted as leaving the closed
    # box at once); any other component, however small, gets its exact slab times.
    with np.errstate(over="ignore"):
        parallel = o + dvec * max(max_range, 1.0) == o
    inside_slab = (o >= lo) & (o <= hi)
    # A ray parallel to a slab either lies within it for all t or never meets it.
    t_near_axis = np.where(parallel, np.where(inside_slab, -np.inf, np.inf), np.minimum(t1, t2))
    t_far_axis = np.where(parallel, np.where(inside_slab, np.inf, -np.inf), np.maximum(t1, t2))
    t_near = t_near_axis.max(axis=-1)
    t_far = t_far_axis.min(axis=-1)
    hit = (t_near <= t_far) & (t_far >= 0)
    t = np.where(hit, np.maximum(t_near, 0.0), np.inf)
    first = t.min(axis=1)
    return np.where(first <= max_range, first, np.inf)
