"""How alike two time-averaged plumes on one 2-D grid are (ours against GADEN's, or half of GADEN's
snapshots against the other half: the noise floor).

- Pearson r over the cells where either field reaches ``floor`` of its own maximum;
- the centroid (concentration-weighted mean position, m) and the spreads (concentration-weighted
  standard deviations, m) along x (the corridor) and y (across it);
- the axis profile: each field summed across the corridor and divided by its total, so a profile
  compares where the mass lies along the corridor whatever the release scale; its Pearson r.

Fields are (ny, nx) on cells of ``cell`` m, row 0 at y = 0.
"""

from __future__ import annotations

import numpy as np

FLOOR = 0.01  # share of each field's maximum that counts a cell in the correlation


def plume_moments(field: np.ndarray, cell: float) -> dict:
    """{"centroid": (2,) m, "spread_x", "spread_y": m} of a non-negative (ny, nx) field."""
    f = np.clip(np.asarray(field, dtype=float), 0.0, None)
    total = f.sum()
    if not total > 0:
        raise ValueError("the plume has no mass: every cell is zero")
    ny, nx = f.shape
    x = (np.arange(nx) + 0.5) * cell
    y = (np.arange(ny) + 0.5) * cell
    px, py = f.sum(axis=0) / total, f.sum(axis=1) / total
    cx, cy = float(px @ x), float(py @ y)
    return {"centroid": np.array([cx, cy]), "spread_x": float(np.sqrt(px @ (x - cx) ** 2)),
            "spread_y": float(np.sqrt(py @ (y - cy) ** 2))}


def axis_profile(field: np.ndarray) -> np.ndarray:
    """(nx,) the field summed across the corridor (over y), as a share of its total."""
    f = np.clip(np.asarray(field, dtype=float), 0.0, None)
    return f.sum(axis=0) / f.sum()


def agreement(ours: np.ndarray, theirs: np.ndarray, cell: float, floor: float = FLOOR) -> dict:
    """Every measure of the module docstring for ``ours`` against ``theirs`` (same grid)."""
    a, b = np.asarray(ours, dtype=float), np.asarray(theirs, dtype=float)
    if a.shape != b.shape:
        raise ValueError(f"fields of shapes {a.shape} and {b.shape} cannot be compared")
    mask = (a >= floor * a.max()) | (b >= floor * b.max())
    r = float(np.corrcoef(a[mask], b[mask])[0, 1])
    ma, mb = plume_moments(a, cell), plume_moments(b, cell)
    pa, pb = axis_profile(a), axis_profile(b)
    return {"pearson_r": r, "cells": int(mask.sum()),
            "centroid_offset_m": float(np.linalg.norm(ma["centroid"] - mb["centroid"])),
            "centroid_ours": ma["centroid"].round(3).tolist(), "centroid_theirs": mb["centroid"].round(3).tolist(),
            "spread_x_ours": ma["spread_x"], "spread_x_theirs": mb["spread_x"],
            "spread_y_ours": ma["spread_y"], "spread_y_theirs": mb["spread_y"],
            "spread_x_ratio": ma["spread_x"] / mb["spread_x"], "spread_y_ratio": ma["spread_y"] / mb["spread_y"],
            "profile_r": float(np.corrcoef(pa, pb)[0, 1]), "peak_ratio": float(a.max() / b.max())}


def noise_floor(snapshots: np.ndarray, cell: float, floor: float = FLOOR) -> dict:
    """:func:`agreement` of the mean of the first half of the snapshots against the second half's."""
    half = len(snapshots) // 2
    return agreement(snapshots[:half].mean(axis=0), snapshots[half:].mean(axis=0), cell, floor)
