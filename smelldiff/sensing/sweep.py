"""The virtual e-nose sweep: the robot follows a serpentine path while the plumes evolve.

The robot moves at ``speed`` m/s along the path and samples at ``sample_rate`` Hz; every gas's
filament simulation advances in lock-step, so the sensor sees the intermittent, time-varying
plume, and MOX channels add their response lag. Samples accumulate into one SweepMap per gas
(the mean reading per visited cell). With ``passes`` > 1 the robot runs the path back and forth
that many times, so each cell's mean averages readings minutes apart: more evidence per case, at
``passes`` times the sweep's duration. A second look (:mod:`smelldiff.sensing.local_look`)
continues in the same plume after the sweep (:class:`PlumeSampler` keeps the simulations going).
The fast path samples time-averaged fields at the same points instead.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from smelldiff.dispersion.concentration import concentration_at
from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig, FilamentSimulation
from smelldiff.dispersion.gases import get_gas
from smelldiff.dispersion.scene import gas_seed
from smelldiff.sensing.local_look import LocalLookConfig, look_stations, look_trajectory
from smelldiff.sensing.sensors import make_sensor
from smelldiff.sensing.sweep_map import SweepMap
from smelldiff.world.fields import GridField
from smelldiff.world.interpolation import sample_linear
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.paths import path_length
from smelldiff.world.segments import path_segment_validity


class SweepPathError(ValueError):
    """A sweep path that leaves the room or enters an obstacle."""


@dataclass(frozen=True)
class SweepConfig:
    speed: float = 0.5  # m/s
    sample_rate: float = 2.0  # Hz
    spin_up: float = 60.0  # s of plume development before the robot starts
    sensor: str = "pid"  # pid | mox
    noise_std: float = 0.0  # ppm (PID)
    mox_model: str = "TGS2620"
    passes: int = 1  # traversals of the path, alternately forward and back

    def __post_init__(self):
        if int(self.passes) != self.passes or self.passes < 1:
            raise ValueError(f"sweep passes must be a whole number >= 1, got {self.passes}")


def repeated_path(path: np.ndarray, passes: int) -> np.ndarray:
    """(P, D) waypoints of ``path`` run ``passes`` times, alternately forward and back (no
    waypoint doubled at a turn)."""
    path = np.asarray(path)
    legs = [path] + [(path[::-1] if k % 2 else path)[1:] for k in range(1, int(passes))]
    return np.concatenate(legs)


def check_sweep_path(path: np.ndarray, maps: PlanningMaps) -> None:
    """Raise :class:`SweepPathError` when a waypoint is outside the room or a segment hits an obstacle."""
    xy = np.asarray(path)[:, :2]
    inside = maps.grid.inside(xy)
    if not inside.all():
        k = int(np.argmin(inside))
        raise SweepPathError(f"sweep waypoint {k} at {xy[k].tolist()} m leaves the room")
    valid = path_segment_validity(maps.inflated, maps.grid.resolution, xy)
    if not valid.all():
        k = int(np.argmin(valid))
        raise SweepPathError(f"sweep segment {k} from {xy[k].tolist()} to {xy[k + 1].tolist()} m enters an obstacle")


def sample_positions(path: np.ndarray, speed: float, sample_rate: float) -> tuple[np.ndarray, np.ndarray]:
    """Sample times (T,) s from the robot's start and positions (T, 3) m along ``path`` at ``speed``."""
    if speed <= 0 or sample_rate <= 0:
        raise ValueError(f"speed and sample_rate must be > 0, got {speed} m/s and {sample_rate} Hz")
    total = path_length(path)
    times = np.arange(0.0, total / speed + 1e-9, 1.0 / sample_rate)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = np.minimum(times * speed, total)
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    frac = np.divide(s - cum[k], seg[k], out=np.zeros_like(s), where=seg[k] > 0)
    return times, path[k] + frac[:, None] * (path[k + 1] - path[k])


class PlumeSampler:
    """Every gas's filament simulation advanced in lock-step with the robot's samples.

    ``spin_up`` s of plume development, then each call of :meth:`sample` continues where the last
    ended, one sample every 1 / ``sample_rate`` s, so a second look can follow the sweep in the same
    plume. ``duration`` (s, spin-up included) only sizes the filament arrays; ``rates`` ({gas: (S,)})
    are the sources' releases relative to the filament model's (default 1 each).
    """

    def __init__(self, domain: DispersionDomain, sources: dict[str, np.ndarray], filament: FilamentConfig,
                 seed: int, spin_up: float, sample_rate: float, duration: float,
                 rates: dict[str, np.ndarray] | None = None):
        steps = 1.0 / (sample_rate * filament.dt)
        if abs(steps - round(steps)) > 1e-6:
            raise ValueError(f"1 / sample_rate ({1 / sample_rate} s) must be a multiple of dt ({filament.dt} s)")
        self.domain = domain
        self.steps_per_sample = int(round(steps))
        self.samples = 0
        self.sims = {gas: FilamentSimulation(domain, pos, get_gas(gas).specific_gravity, filament,
                                             gas_seed(seed, gas), duration, (rates or {}).get(gas))
                     for gas, pos in sources.items()}
        for sim in self.sims.values():
            sim.run(spin_up)

    def sample(self, positions: np.ndarray) -> dict[str, np.ndarray]:
        """{gas: (T,) ppm} at ``positions`` (T, 3) m, one sample interval apart."""
        out = {gas: np.zeros(len(positions)) for gas in self.sims}
        for k in range(len(positions)):
            if self.samples:
                for sim in self.sims.values():
                    for _ in range(self.steps_per_sample):
                        sim.step()
            for gas, sim in self.sims.items():
                out[gas][k] = concentration_at(positions[k : k + 1], sim.live(), self.domain.kind,
                                               self.domain.grid.resolution)[0]
            self.samples += 1
        return out


def sensor_maps(true_ppm: dict[str, np.ndarray], positions: np.ndarray, config: SweepConfig, grid, seed: int,
                meta: dict, used: np.ndarray | None = None) -> tuple[dict[str, SweepMap], dict[str, np.ndarray]]:
    """The e-nose's readings of ``true_ppm`` ({gas: (T,) ppm}, one sample interval apart) and one
    SweepMap per gas of the samples ``used`` ((T,) bool; None: all) at ``positions`` (T, 3) m.
    The noise draws are sequential, so the readings of a series' first samples do not depend on
    what follows them."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, 7]))
    keep = slice(None) if used is None else np.asarray(used, dtype=bool)
    out, readings = {}, {}
    for gas, ppm in true_ppm.items():
        kwargs = {"noise_std": config.noise_std} if config.sensor == "pid" else {"model": config.mox_model}
        sensor = make_sensor(config.sensor, gas, **kwargs)
        reading = sensor.read(ppm, 1.0 / config.sample_rate, rng)
        readings[gas] = reading
        value = sensor.to_ppm(reading) if config.sensor == "mox" else reading
        out[gas] = SweepMap.accumulate(gas, grid, positions[keep], value[keep], "ppm",
                                       {"mode": "time_resolved", "sensor": config.sensor, "seed": seed,
                                        "samples": int(len(value[keep]))} | meta)
    return out, readings


def run_sweep(domain: DispersionDomain, sources: dict[str, np.ndarray], path: np.ndarray,
              config: SweepConfig = SweepConfig(), filament: FilamentConfig = FilamentConfig(),
              seed: int = 0, look: LocalLookConfig | None = None,
              centre: Callable[[dict[str, SweepMap]], np.ndarray] | None = None,
              rates: dict[str, np.ndarray] | None = None, looks: int = 1) -> tuple[dict[str, SweepMap], dict]:
    """Time-resolved sweep: one SweepMap per gas in ``sources`` ({gas: (S, 3) m}, released at
    ``rates`` {gas: (S,)} times the filament model's rate; default 1 each).

    Returns the maps and a record {"times", "positions", "true_ppm": {gas: (T,)}, "readings": ...}.
    With ``look``, the robot then takes a second look (:mod:`smelldiff.sensing.local_look`) around
    ``centre(maps)``, one point (2,) m or several (K, 2) m, in the same plume (``centre`` may return
    None: no look is taken, and the record is the sweep's alone); the record's "looked" holds the maps of the sweep's
    and the dwelling readings together and "stations" the (S, 2) m stations. Up to ``looks`` looks
    are taken in turn, each around ``centre`` of the maps so far (sweep and earlier looks), until
    ``centre`` returns None; "looks" counts them. The returned maps stay the sweep's alone,
    identical to a sweep without the look.
    """
    if int(looks) != looks or looks < 1:
        raise ValueError(f"looks must be a whole number >= 1, got {looks!r}")
    maps = PlanningMaps(domain.room)
    check_sweep_path(path, maps)
    if (look is None) != (centre is None):
        raise ValueError("a second look needs both its settings (look) and where to look (centre)")
    times, positions = sample_positions(repeated_path(path, config.passes), config.speed, config.sample_rate)
    sampler = PlumeSampler(domain, sources, filament, seed, config.spin_up, config.sample_rate,
                           config.spin_up + times[-1] + filament.dt, rates)
    true_ppm = sampler.sample(positions)
    grid, meta = domain.grid.planar(), {"duration_s": float(times[-1])}
    out, readings = sensor_maps(true_ppm, positions, config, grid, seed, meta)
    record = {"times": times, "positions": positions, "true_ppm": true_ppm, "readings": readings}
    if look is None:
        return out, record
    where = centre(out)
    if where is None:  # the caller saw enough in the sweep: no second look
        return out, record
    used = np.ones(len(times), dtype=bool)
    stations, travel, dwell = [], [], []
    while where is not None and len(stations) < looks:
        here = look_stations(where, maps, look)
        more, dwelling = look_trajectory(positions[-1], here, config.speed, config.sample_rate, look.dwell)
        more_ppm = sampler.sample(more)
        true_ppm = {gas: np.concatenate([v, more_ppm[gas]]) for gas, v in true_ppm.items()}
        positions = np.concatenate([positions, more])
        used = np.concatenate([used, dwelling])
        stations.append(here)
        travel.append(more)
        dwell.append(dwelling)
        looked, _ = sensor_maps(true_ppm, positions, config, grid, seed,
                                meta | {"look_stations": int(sum(len(x) for x in stations)), "looks": len(stations)},
                                used)
        where = centre(looked) if len(stations) < looks else None
    return out, record | {"looked": looked, "looks": len(stations), "stations": np.concatenate(stations),
                          "look_positions": np.concatenate(travel), "dwelling": np.concatenate(dwell)}


def fast_sweep(fields: dict[str, GridField], path: np.ndarray, maps: PlanningMaps,
               config: SweepConfig = SweepConfig()) -> dict[str, SweepMap]:
    """Fast path: sample time-averaged planes at the sweep's sample points (no plume dynamics)."""
    check_sweep_path(path, maps)
    _, positions = sample_positions(repeated_path(path, config.passes), config.speed, config.sample_rate)
    out = {}
    for gas, f in fields.items():
        values = sample_linear(f.values, f.grid, positions[:, :2])
        out[gas] = SweepMap.accumulate(gas, f.grid, positions, values, f.units,
                                       {"mode": "time_averaged", "samples": len(positions)})
    return out


def map_difference(a: SweepMap, b: SweepMap) -> dict:
    """RMS and max difference of two maps over the cells both observed, relative to b's peak."""
    both = a.observed & b.observed
    diff = a.mean[both] - b.mean[both]
    peak = max(float(b.mean[both].max(initial=0.0)), 1e-12)
    return {"rms_relative": float(math.sqrt(np.mean(diff**2)) / peak) if both.any() else float("nan"),
            "max_relative": float(np.abs(diff).max(initial=0.0) / peak)}
