"""One mission end to end, every stage timed (conf/mission/default.yaml holds the deployed settings).

Stages: flow (the room's solved flow, cached), grounding (the request against the gas catalogue,
so the robot knows which gas to look at twice; where that answer is not a gas the sweep found, the
request within the gases it found), sweep (the e-nose on the serpentine path while
the leaks' filament plumes evolve; when the requested gas's posterior is wide, a second look
around its mode in the same plume, :mod:`smelldiff.sensing.local_look`), inference (zones and a
source per zone, :mod:`smelldiff.mission.localise`), graph, query (the request grounded to one
zone's source; ``absent`` and no goal when nothing matches), plan (the configured planner from
the spawn to that goal, projected out of obstacles) and execute (MuJoCo, optional).
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.graph.olfactory_graph import OlfactoryGraph
from smelldiff.mapping.source_term import SourceTermConfig, worker_threads
from smelldiff.mapping.zones import ZoneConfig, extract_zones
from smelldiff.mission.leaks import Leak, by_gas, parse_leaks, rates_by_gas
from smelldiff.mission.localise import LocaliseConfig, localise_gas
from smelldiff.sensing.local_look import LocalLookConfig
from smelldiff.sensing.sweep import SweepConfig, run_sweep
from smelldiff.world.coverage import serpentine_path
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import Room, load_room


@dataclass(frozen=True)
class SecondLook:
    """When and how the robot looks twice: if the requested gas's credible radius exceeds ``when``
    m, it dwells ``dwell`` s at stations ``spacing`` m apart within ``radius`` m of the mode
    (``around: mode``) or of any cell of the posterior's credible region (``around: credible``:
    where the posterior is unsure, e.g. along a plume's axis, which one sweep cannot resolve), at
    most ``max_stations`` of them (the lattice widens to fit); and again around the new posterior,
    up to ``looks`` looks in all, while the radius stays over ``when``."""

    when: float = 0.3  # m
    radius: float = 0.8  # m
    spacing: float = 0.2  # m
    dwell: float = 3.0  # s
    looks: int = 1
    around: str = "mode"  # mode | credible
    max_stations: int | None = None

    def __post_init__(self):
        if int(self.looks) != self.looks or self.looks < 1:
            raise ValueError(f"second_look.looks must be a whole number >= 1, got {self.looks!r}")
        if self.around not in ("mode", "credible"):
            raise ValueError(f"second_look.around must be 'mode' or 'credible', got {self.around!r}")

    def look(self) -> LocalLookConfig:
        return LocalLookConfig(self.radius, self.spacing, self.dwell, self.max_stations)

    def points(self, post) -> np.ndarray | None:
        """Where to look (the mode first, the lattice's anchor) for the posterior ``post``; None when
        its credible radius is within ``when``."""
        if post.radius <= self.when:
            return None
        return post.mode[None] if self.around == "mode" else np.vstack([post.mode, post.region])


@dataclass
class MissionResult:
    """What a mission produced; ``times`` {stage: s}; ``execution`` None when not executed."""

    leaks: list[Leak]
    request: str
    answer: dict
    graph: OlfactoryGraph
    sweeps: dict  # {gas: SweepMap}, the requested gas's with the second look's readings
    goal: np.ndarray | None
    plan: object | None  # PlanResult
    execution: object | None  # ExecutionRecord
    looks: int  # second looks taken (up to second_look.looks)
    times: dict = field(default_factory=dict)

    @property
    def looked(self) -> bool:
        """Whether the robot took a second look."""
        return self.looks > 0

    def truth(self) -> np.ndarray | None:
        """The true leak of the answered zone: the nearest leak of its gas to the goal (m)."""
        if self.goal is None:
            return None
        same = [np.asarray(leak.position[:2]) for leak in self.leaks if leak.gas == self.answer["gas"]]
        return min(same, key=lambda p: np.linalg.norm(p - self.goal)) if same else None

    def to_json(self) -> dict:
        out = {"request": self.request, "gas": self.answer["gas"], "accepted": self.answer["accepted"],
               "absent": self.answer["absent"], "reason": self.answer["reason"], "zone": self.answer["zone"],
               "zones": self.answer["zones"], "goal": None if self.goal is None else self.goal.tolist(),
               "looked_twice": self.looked, "looks": self.looks, "times_s": self.times,
               "leaks": [{"gas": k.gas, "position": list(k.position), "rate": k.rate} for k in self.leaks]}
        zone = next((z for z in self.graph.zones if z.id == self.answer["zone"]), None)
        out["estimate"] = None if zone is None else {"position": zone.source.estimate, "method": zone.source.method,
                                                     "posterior": zone.source.posterior}
        truth = self.truth()
        out["source_error_m"] = None if truth is None else float(np.linalg.norm(self.goal - truth))
        if self.plan is not None:
            out["route"] = self.plan.to_json()
        if self.execution is not None:
            rec = self.execution
            out["execution"] = rec.summary() | {
                "arrival_error_m": None if truth is None else float(np.linalg.norm(rec.final_pose[:2] - truth))}
        return out


@lru_cache(maxsize=4)
def _grounder(name: str):
    """One grounder (and its text encoder) per conf/grounding/ entry and process."""
    from smelldiff.graph.grounding import default_grounder

    return default_grounder(name)


@contextmanager
def _timed(times: dict, name: str, progress: bool):
    if progress:
        print(f"[mission] {name} ...", flush=True)
    t0 = time.perf_counter()
    yield
    times[name] = times.get(name, 0.0) + time.perf_counter() - t0


@dataclass
class Mission:
    """A mission's settings (conf/mission/); :meth:`run` takes the leaks and the request."""

    world: str | Room
    flow: object  # a flow backend (conf/flow/), composed by the mission config
    planner: object  # a planner (conf/planner/)
    sweep: dict  # SweepConfig fields
    filament: FilamentConfig  # conf/dispersion/
    zones: dict  # ZoneConfig fields
    localise: dict  # LocaliseConfig fields
    source_term: dict  # SourceTermConfig fields
    second_look: dict | None  # SecondLook fields; None: never
    follower: dict | None  # FollowerConfig fields; None: plan only
    lane_spacing: float = 0.5  # m
    grounding: str = "default"  # conf/grounding/
    seed: int = 0

    def __post_init__(self):
        self.sweep_config = SweepConfig(**self.sweep)
        if not isinstance(self.filament, FilamentConfig):
            raise TypeError(f"mission filament must be a FilamentConfig (conf/dispersion/filament.yaml), got "
                            f"{type(self.filament).__name__}")
        self.zone_config = ZoneConfig(**self.zones)
        self.localise_config = LocaliseConfig(**self.localise)
        self.term = SourceTermConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in self.source_term.items()})
        self.look = None if self.second_look is None else SecondLook(**self.second_look)

    def grounder(self):
        return _grounder(self.grounding)

    def run(self, leaks, request: str, execute: bool = True, progress: bool = False,
            route: bool = True) -> MissionResult:
        """Send the robot to the leak that ``request`` names among ``leaks`` ([{gas, position}, ...]);
        ``route=False`` stops at the goal (for callers that plan with planners of their own)."""
        times: dict = {}
        with _timed(times, "flow", progress):
            room = self.world if isinstance(self.world, Room) else load_room(self.world)
            flow = self.flow.solve(room)
            domain = DispersionDomain.build(room, flow)
        leaks = parse_leaks(leaks, domain)
        with _timed(times, "grounding", progress):
            wanted = self.grounder().ground(request)
        target = wanted.named[0] if wanted.named else (wanted.gas if wanted.accepted else None)
        models: dict = {}
        seen: dict = {}  # gas -> (sweep map, its zones and estimates): a map is inferred once

        def inferred(gas: str, sweep):
            if gas in seen and seen[gas][0] is sweep:
                return seen[gas][1]
            zones, smooth = extract_zones(sweep, self.zone_config)
            if not zones:
                return zones, []
            # one model per gas, extended where the second look brings zones elsewhere
            found, models[gas] = localise_gas(domain, sweep, zones, smooth, self.filament, self.term,
                                              self.localise_config, models.get(gas))
            seen[gas] = (sweep, (zones, found))
            return seen[gas][1]

        def second_look_centre(sweeps):
            nonlocal target
            if target not in sweeps:  # the request may be a gas the sweep found, second over the catalogue
                inside = self.grounder().within(wanted, list(sweeps))
                target = inside.gas if inside is not None and inside.accepted else target
            if self.look is None or target not in sweeps or self.localise_config.estimator != "source_term":
                return None
            with _timed(times, "inference", progress):
                _, found = inferred(target, sweeps[target])
            if not found:
                return None
            return self.look.points(found[0][1])  # zones come strongest first

        with _timed(times, "sweep", progress):
            path = serpentine_path(room, lane_spacing=self.lane_spacing)
            sweeps, record = run_sweep(domain, by_gas(leaks), path, self.sweep_config, self.filament,
                                       self.seed, None if self.look is None else self.look.look(),
                                       None if self.look is None else second_look_centre, rates_by_gas(leaks),
                                       1 if self.look is None else self.look.looks)
        times["sweep"] -= times.get("inference", 0.0)
        looks = int(record.get("looks", 0))
        if looks:
            sweeps = sweeps | {target: record["looked"][target]}
        with _timed(times, "inference", progress):
            zones, estimates = {}, {}
            # gases are independent: with several threads one's factorisation and likelihood overlap
            # another's back-substitutions (each result lands under its own key)
            with worker_threads(self.localise_config.threads) as pool:
                done = dict(zip(sweeps, pool.map(lambda item: inferred(*item), sweeps.items()), strict=True))
            for gas, (zones[gas], found) in done.items():
                if found:
                    estimates[gas] = [est for est, _ in found]
        with _timed(times, "graph", progress):
            provenance = {"world": room.name, "flow": flow.meta.get("backend"), "seed": self.seed,
                          "estimator": self.localise_config.estimator, "looked_twice": looks > 0}
            graph = OlfactoryGraph.build(room, zones, estimates, self.grounder().encoder, provenance)
        with _timed(times, "query", progress):
            answer = graph.query(request, self.grounder())
        goal = None if answer["goal"] is None else np.asarray(answer["goal"], dtype=float)
        plan = executed = None
        if goal is not None and route:
            maps = PlanningMaps(room)
            with _timed(times, "plan", progress):
                field_ = sweeps[answer["gas"]].mean
                plan = self.planner.plan(maps, room.spawn[:2], goal, field_ / max(float(field_.max()), 1e-12))
            if execute and self.follower is not None and plan.success:
                from smelldiff.execution.follower import FollowerConfig, execute_route

                with _timed(times, "execute", progress):
                    executed = execute_route(room, plan.path, np.asarray(room.spawn, dtype=float),
                                            FollowerConfig(**self.follower))
        return MissionResult(leaks, request, answer, graph, sweeps, goal, plan, executed, looks, times)


def locate(sweep, domain: DispersionDomain, filament: FilamentConfig = FilamentConfig(),
           term: SourceTermConfig = SourceTermConfig(), localise: LocaliseConfig = LocaliseConfig(),
           zones: ZoneConfig = ZoneConfig()) -> list:
    """Posteriors of every zone of one saved sweep map in ``domain`` (``smelldiff locate``)."""
    found, smooth = extract_zones(sweep, zones)
    if not found:
        return []
    return [post for _, post in localise_gas(domain, sweep, found, smooth, filament, term, localise)[0]]
