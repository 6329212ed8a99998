"""The deployable correction: a peak-local gate plus a forward-matching library, fitted on a study's
training split and saved as JSON (``smelldiff.correction_model``).

``correct`` takes an observed peak, the inlet setting and the flow map, casts the ray from the
peak along the mean flow within 0.4 m, and, when the gate fires, replaces the peak by the average
source of the nearest library peaks at the same inlet. It never sees the true source.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from smelldiff.correction.gate import FLOW_RADIUS, forward_match, mean_flow_near, ray_distance

MODEL_SCHEMA = "smelldiff.correction_model"
MODEL_VERSION = 1


class CorrectionModelError(ValueError):
    """A correction model file that is missing, damaged or of another room."""


@dataclass
class CorrectionModel:
    world: str
    room_hash: str
    gas: str
    observed: str  # which observed-peak definition the library and thresholds use
    l_max: float  # m
    u_min: float  # m/s
    inlets: list[float]  # library: one entry per training configuration
    peaks: list[list[float]]
    sources: list[list[float]]

    def correct(self, peak, inlet: float, flow, boxes: np.ndarray) -> dict:
        """{"raw", "corrected", "fires", "l_p", "u_p", "l_max", "u_min", "inlet", "ties"} for one
        observed peak [x, y] m at inlet setting ``inlet`` m/s, with the flow map ``flow``."""
        p = np.asarray(peak, dtype=float)[:2]
        u = np.asarray(mean_flow_near(flow, p, FLOW_RADIUS))
        ell = float(ray_distance(p[None], u[None], np.asarray(boxes, dtype=float))[0])
        speed = float(np.linalg.norm(u))
        fires = bool(ell <= self.l_max and speed >= self.u_min)
        out = {"raw": p.tolist(), "corrected": p.tolist(), "fires": fires, "l_p": ell if np.isfinite(ell) else None,
               "u_p": speed, "l_max": self.l_max, "u_min": self.u_min, "inlet": float(inlet), "ties": 0}
        lib_inlets = np.asarray(self.inlets)
        if fires:
            if not np.any(np.isclose(lib_inlets, inlet)):
                raise CorrectionModelError(f"the correction library has no case at inlet {inlet} m/s (it holds "
                                           f"{sorted(set(self.inlets))})")
            nearest = lib_inlets[np.argmin(np.abs(lib_inlets - inlet))]
            est, ties = forward_match(p[None], np.array([nearest]), np.asarray(self.peaks), np.asarray(self.sources),
                                      lib_inlets)
            out |= {"corrected": est[0].tolist(), "ties": int(ties[0])}
        return out

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps({"schema": MODEL_SCHEMA, "version": MODEL_VERSION, **asdict(self)}, indent=1))
        return path

    @classmethod
    def load(cls, path: str | Path) -> CorrectionModel:
        path = Path(path)
        try:
            data = json.loads(path.read_text())
        except FileNotFoundError:
            raise CorrectionModelError(f"correction model {path} does not exist") from None
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise CorrectionModelError(f"correction model {path} is damaged ({e})") from None
        if not isinstance(data, dict) or data.get("schema") != MODEL_SCHEMA or data.get("version") != MODEL_VERSION:
            raise CorrectionModelError(f"{path} is not a version-{MODEL_VERSION} correction model")
        fields = set(cls.__dataclass_fields__)
        if not fields <= set(data):
            raise CorrectionModelError(f"{path} lacks {sorted(fields - set(data))}")
        model = cls(**{k: data[k] for k in fields})
        n = len(model.inlets)
        if not (len(model.peaks) == len(model.sources) == n and n > 0):
            raise CorrectionModelError(f"{path}: library lists differ in length or are empty")
        return model


def released_model_path(world: str) -> Path:
    """Where the released correction model of a room lives (package data)."""
    return Path(__file__).resolve().parents[1] / "checkpoints" / "correction" / f"{world}.json"
