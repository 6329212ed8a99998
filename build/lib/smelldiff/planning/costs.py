"""The paper's per-cell traversal cost (Section "Costs, metrics, and validity").

cost = 1 + clearance_weight * max(0, 1 - D / clearance_distance) + gas_weight * (1 - C),
with D the clearance in m and C the normalised concentration in [0, 1]. An edge is charged its
step length times the cost of the cell it enters.
"""

from __future__ import annotations

import numpy as np


def cell_cost(
    clearance: np.ndarray,
    concentration: np.ndarray | None,
    gas_weight: float,
    clearance_weight: float,
    clearance_distance: float,
) -> np.ndarray:
    """Per-cell cost multiplier, same shape as ``clearance`` (dimensionless, >= 1).

    Parameters
    ----------
    clearance
        (ny, nx) distance in m to the nearest original occupied cell.
    concentration
        (ny, nx) normalised concentration C in [0, 1], or None for C = 0.
    gas_weight
        w_g: 0 for plain A*, 2 for gas-guided A* in the paper.
    clearance_weight, clearance_distance
        0.5 and 0.60 m in the paper.
    """
    penalty = clearance_weight * np.maximum(0.0, 1.0 - np.asarray(clearance) / clearance_distance)
    c = np.zeros_like(penalty) if concentration is None else np.asarray(concentration, dtype=float)
    if c.shape != penalty.shape:
        raise ValueError(f"concentration shape {c.shape} does not match the map shape {penalty.shape}")
    if c.size and (c.min() < 0 or c.max() > 1):
        raise ValueError("concentration C must be normalised to [0, 1]")
    return 1.0 + penalty + gas_weight * (1.0 - c)
