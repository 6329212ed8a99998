"""What every planner returns."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np


class PlanningInputError(ValueError):
    """A start or goal the planner cannot use (inside an obstacle, outside the room)."""


@dataclass
class PathMetrics:
    """Common route metrics (paper, Section "Costs, metrics, and validity").

    length : m; exposure : mean normalised concentration over the 0.05 m samples;
    clearance : minimum distance (m) of those samples to the original occupied cells;
    valid : every segment passes the continuous checker on the inflated grid.
    """

    length: float
    exposure: float
    clearance: float
    valid: bool


@dataclass
class PlanResult:
    """A planner's answer: ``path`` (K, 2) in m, success, reason and metrics.

    ``runtime_ms`` covers the planner's own computation only (search and shortcutting, or
    denoising and guidance), as in the paper. ``info`` holds planner-specific extras.
    """

    planner: str
    success: bool
    reason: str
    path: np.ndarray
    metrics: PathMetrics | None
    runtime_ms: float
    info: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        m = asdict(self.metrics) if self.metrics else {"length": None, "exposure": None, "clearance": None}
        return {
            "planner": self.planner,
            "success": self.success,
            "reason": self.reason,
            "path": np.asarray(self.path).round(6).tolist(),
            "length": m["length"],
            "exposure": m["exposure"],
            "clearance": m["clearance"],
            "runtime_ms": self.runtime_ms,
            **{k: v for k, v in self.info.items() if isinstance(v, (bool, int, float, str, list, dict))},
        }
