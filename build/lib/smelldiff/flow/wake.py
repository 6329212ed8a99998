"""Recirculation behind and stagnation in front of an obstacle, read off a flow along the line
through the obstacle's centre parallel to the inlet flow (x)."""

from __future__ import annotations

import numpy as np

from smelldiff.flow.field import FlowField
from smelldiff.world.room import Box


def wake_metrics(flow: FlowField, box: Box, inlet_speed: float, stagnation_fraction: float = 0.1,
                 spacing: float = 0.01) -> dict:
    """Recirculation and stagnation along y = box centre for flow in +x.

    Returns
    -------
    dict (m, m/s)
        recirculation_start / _end / _length: where u < 0 behind the rear face (x > box max x);
        reverse_u_min: the strongest reverse velocity there; stagnation_start / _length: the
        stretch ahead of the front face where speed < ``stagnation_fraction`` x inlet speed.
    """
    (x0, y0), (x1, y1) = box.footprint()
    yc = 0.5 * (y0 + y1)
    extent = flow.grid.extent
    behind = np.arange(x1 + spacing, extent[0] - 0.5 * flow.grid.resolution, spacing)
    u_behind = flow.sample(np.column_stack([behind, np.full_like(behind, yc)]))[:, 0]
    reverse = u_behind < 0
    out = {"recirculation_start": None, "recirculation_end": None, "recirculation_length": 0.0,
           "reverse_u_min": float(u_behind.min(initial=0.0))}
    if reverse.any():
        first = int(np.argmax(reverse))
        after = np.flatnonzero(~reverse[first:])
        last = first + (int(after[0]) if len(after) else len(reverse) - first)
        end = float(behind[last]) if last < len(behind) else float(extent[0])
        out.update(recirculation_start=float(behind[first]), recirculation_end=end,
                   recirculation_length=float(end - x1))
    ahead = np.arange(x0 - spacing, 0.5 * flow.grid.resolution, -spacing)
    speed_ahead = np.linalg.norm(flow.sample(np.column_stack([ahead, np.full_like(ahead, yc)])), axis=1)
    slow = speed_ahead < stagnation_fraction * inlet_speed
    n_slow = int(np.argmin(slow)) if not slow.all() else len(slow)
    out["stagnation_length"] = float(n_slow * spacing)
    out["stagnation_start"] = float(x0 - n_slow * spacing)
    return out
