"""The normalised trajectory frame: positions in [-1, 1]^2 by room width and height."""

from __future__ import annotations

import numpy as np


def to_normalised(xy, extent) -> np.ndarray:
    """World [x, y] m (..., 2) -> [-1, 1]^2 given the room ``extent`` [W, H] m."""
    return 2.0 * np.asarray(xy, dtype=float) / np.asarray(extent, dtype=float)[:2] - 1.0


def from_normalised(uv, extent) -> np.ndarray:
    """[-1, 1]^2 (..., 2) -> world [x, y] m."""
    return (np.asarray(uv, dtype=float) + 1.0) * 0.5 * np.asarray(extent, dtype=float)[:2]
