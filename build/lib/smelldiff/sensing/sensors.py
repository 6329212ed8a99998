"""Virtual gas sensors (one channel per gas, the paper's known-identity setting) and an anemometer.

PID: reads ppm / correction factor, with optional seeded Gaussian noise (ppm). GADEN's PID does
not respond to methane or hydrogen; ``gaden_response=True`` reproduces that, the default reads
every channel with correction factor 1.

MOX (GADEN): Rs/R0 = A C^B per gas, clipped at the clean-air value S_air, passed through a
first-order low-pass alpha = dt / (tau + dt) with tau_rise while the resistance falls and
tau_decay otherwise; the output is Rs = (Rs/R0) R0 in Ohm. Only gases with a published response
for the chosen sensor model can be read.

Anemometer (GADEN): Gaussian noise of ``direction_std`` rad on the direction and ``speed_std``
m/s on the speed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np

PID_CORRECTION = {"ethanol": 10.47, "propanol": 2.7, "chlorine": 1.0, "acetone": 1.4}  # GADEN
PID_BLIND = {"methane", "hydrogen"}

MOX_MODELS = {  # GADEN: R0 (Ohm), S_air, tau_rise, tau_decay (s), {gas: (A, B)}
    "TGS2620": (3000.0, 21.0, 2.96, 15.71, {"ethanol": (62.32, -0.7155), "methane": (120.6, -0.4877)}),
    "TGS2600": (50000.0, 1.0, 4.8, 18.75, {"ethanol": (0.6796, -0.3196), "methane": (1.018, -0.07284)}),
    "TGS2611": (3740.0, 8.8, 3.44, 6.35, {"ethanol": (51.11, -0.3658), "methane": (38.46, -0.4289)}),
}


class SensorError(ValueError):
    """A sensor asked to read a gas it has no response for."""


@dataclass
class PIDSensor:
    """Photo-ionisation detector; output in ppm (isobutylene-equivalent when a factor applies)."""

    gas: str
    noise_std: float = 0.0  # ppm
    gaden_response: bool = False
    units: str = "ppm"

    def __post_init__(self):
        self.factor = PID_CORRECTION.get(self.gas, 1.0) if self.gaden_response else 1.0
        self.blind = self.gaden_response and self.gas in PID_BLIND

    def read(self, ppm: np.ndarray, dt: float, rng: np.random.Generator) -> np.ndarray:
        """Readings for a time series of true concentrations ``ppm`` (T,) sampled every ``dt`` s."""
        out = np.zeros_like(ppm) if self.blind else np.asarray(ppm, dtype=float) / self.factor
        if self.noise_std > 0:
            out = np.maximum(out + rng.normal(0.0, self.noise_std, size=out.shape), 0.0)
        return out


@numba.njit(cache=True)
def _first_order(target, start, dt, tau_rise, tau_decay):
    """Asymmetric first-order low-pass (a recursive filter: inherently sequential)."""
    out = np.empty_like(target)
    state = start
    for k in range(target.shape[0]):
        tau = tau_rise if target[k] < state else tau_decay
        state += dt / (tau + dt) * (target[k] - state)
        out[k] = state
    return out


@dataclass
class MOXSensor:
    """Metal-oxide sensor with GADEN's response and asymmetric first-order lag; output in Ohm."""

    gas: str
    model: str = "TGS2620"
    units: str = "Ohm"

    def __post_init__(self):
        if self.model not in MOX_MODELS:
            raise SensorError(f"unknown MOX model {self.model!r}; known: {sorted(MOX_MODELS)}")
        self.r0, self.s_air, self.tau_rise, self.tau_decay, table = MOX_MODELS[self.model]
        if self.gas not in table:
            raise SensorError(f"MOX {self.model} has no published response for {self.gas!r} "
                              f"(known: {sorted(table)}); use a PID channel for it")
        self.a, self.b = table[self.gas]

    def steady_ratio(self, ppm: np.ndarray) -> np.ndarray:
        """Rs/R0 at steady state for concentrations in ppm (S_air in clean air)."""
        ppm = np.asarray(ppm, dtype=float)
        with np.errstate(divide="ignore"):
            ratio = np.where(ppm > 0, self.a * np.power(np.maximum(ppm, 1e-12), self.b), self.s_air)
        return np.clip(ratio, 0.01, self.s_air)

    def read(self, ppm: np.ndarray, dt: float, rng: np.random.Generator | None = None) -> np.ndarray:
        """Resistance in Ohm for a time series ``ppm`` (T,) every ``dt`` s, starting in clean air."""
        return _first_order(self.steady_ratio(ppm), self.s_air, dt, self.tau_rise, self.tau_decay) * self.r0

    def to_ppm(self, ohm: np.ndarray) -> np.ndarray:
        """Invert the steady response (ppm that would give this resistance); 0 at clean air."""
        ratio = np.asarray(ohm, dtype=float) / self.r0
        ppm = np.power(np.clip(ratio, 1e-9, None) / self.a, 1.0 / self.b)
        return np.where(ratio >= self.s_air - 1e-9, 0.0, ppm)


@dataclass
class Anemometer:
    """Wind sensor: returns noisy (speed m/s, direction rad) of the true wind vectors (T, 2)."""

    direction_std: float = 0.1
    speed_std: float = 0.01
    units: tuple = field(default=("m/s", "rad"))

    def read(self, wind: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        wind = np.atleast_2d(wind)
        speed = np.linalg.norm(wind[:, :2], axis=1)
        direction = np.arctan2(wind[:, 1], wind[:, 0])
        return (np.maximum(speed + rng.normal(0, self.speed_std, len(speed)), 0.0),
                direction + rng.normal(0, self.direction_std, len(direction)))


def make_sensor(kind: str, gas: str, **kwargs):
    """``pid`` or ``mox`` sensor for ``gas``."""
    if kind == "pid":
        return PIDSensor(gas, **kwargs)
    if kind == "mox":
        return MOXSensor(gas, **kwargs)
    raise SensorError(f"unknown sensor kind {kind!r}; choose 'pid' or 'mox'")
