"""Leaks: a gas of the catalogue at a free position in the room, checked before any simulation."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.gases import get_gas

DEFAULT_HEIGHT = 0.5  # m, a leak given as [x, y] sits at the e-nose's sweep height
MAX_RATE = 100.0  # a leak's release relative to the filament model's: more would overflow the filament arrays


@dataclass(frozen=True)
class Leak:
    """A steady leak of ``gas`` at ``position`` [x, y, z] m releasing ``rate`` times the filament
    model's release (conf/dispersion/: ``release_rate`` filaments a second of fixed mass)."""

    gas: str
    position: tuple[float, float, float]
    rate: float = 1.0


def parse_leaks(leaks: Sequence, domain: DispersionDomain) -> list[Leak]:
    """Leaks from ``[{gas, position, rate?}, ...]`` (or Leak objects); a position may be [x, y]
    (z = 0.5 m), the rate defaults to 1.

    Raises ValueError naming the leak: an unknown gas, a position that is not 2 or 3 finite
    numbers, outside the room or inside an obstacle, a rate that is not a number in (0, 100]; no
    leak at all."""
    if not leaks:
        raise ValueError("a mission needs at least one leak")
    out = []
    for i, leak in enumerate(leaks):
        gas, pos, rate = (leak.gas, leak.position, leak.rate) if isinstance(leak, Leak) else (
            (leak.get("gas"), leak.get("position"), leak.get("rate", 1.0)) if isinstance(leak, Mapping)
            else (None, None, None))
        if not isinstance(gas, str):
            raise ValueError(f"leaks[{i}] must give a gas name and a position, got {leak!r}")
        get_gas(gas)  # an unknown gas lists the catalogue
        try:
            p = [float(v) for v in pos]
        except (TypeError, ValueError):
            raise ValueError(f"leaks[{i}] ({gas}) position must be 2 or 3 numbers (m), got {pos!r}") from None
        if len(p) not in (2, 3) or not np.all(np.isfinite(p)):
            raise ValueError(f"leaks[{i}] ({gas}) position must be 2 or 3 finite numbers (m), got {pos!r}")
        p = p + [DEFAULT_HEIGHT] if len(p) == 2 else p
        domain.check_point(np.array(p), f"leaks[{i}] ({gas}) position")
        try:
            q = float(rate)
        except (TypeError, ValueError):
            q = float("nan")
        if isinstance(rate, bool) or not 0 < q <= MAX_RATE:
            raise ValueError(f"leaks[{i}] ({gas}) rate must be a number in (0, {MAX_RATE:g}] (relative release), "
                             f"got {rate!r}")
        out.append(Leak(gas, (p[0], p[1], p[2]), q))
    return out


def by_gas(leaks: list[Leak]) -> dict[str, np.ndarray]:
    """{gas: (S, 3) m} in the order the gases first appear."""
    return _grouped(leaks, "position")


def rates_by_gas(leaks: list[Leak]) -> dict[str, np.ndarray]:
    """{gas: (S,) relative release}, in the order of :func:`by_gas`."""
    return _grouped(leaks, "rate")


def _grouped(leaks: list[Leak], attribute: str) -> dict[str, np.ndarray]:
    out: dict[str, list] = {}
    for leak in leaks:
        out.setdefault(leak.gas, []).append(getattr(leak, attribute))
    return {g: np.asarray(v, dtype=float) for g, v in out.items()}
