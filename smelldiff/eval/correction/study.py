"""The geometry study: one record per (room, inlet setting, source position), from our own physics.

For every configuration the generator simulates the gas, sweeps the room with the e-nose, and
records the source, the inlet setting, the true peak of the time-averaged field at z = 0.5 m (raw
grid maximum and Gaussian-smoothed), the observed peak of the sweep map (raw maximum over the
visited cells and the smoothed zone peak), and the mean flow within 0.4 m of the source and of
each peak. The flow is solved once per (room, inlet) and cached; configurations run in a process
pool with a progress bar. Each record is written atomically to ``<out>/records/<id>.json``, so an
interrupted study resumes where it stopped and gives identical records (every configuration
draws from its own seed). With ``maps`` on, the sweep map (mean reading per visited cell) and the
time-averaged plane are kept beside each record in ``<id>.npz``, for whole-map matching.

``physics``: ``filament`` (the GADEN-style model, ``obstacle_mode`` gaden or slide) or
``mean_field`` (the steady Eulerian solver; its sweep samples the field along the same path).
With ``local_look`` the robot also takes a second look around the sweep's smoothed peak
(:mod:`smelldiff.sensing.local_look`): the kept map holds the dwelling readings too, while the
observed peaks stay the sweep's.
"""

from __future__ import annotations

import hashlib
import json
import os
import zlib
from collections.abc import Mapping
from concurrent.futures import ProcessPoolExecutor
from dataclasses import MISSING, asdict, dataclass
from pathlib import Path

import numpy as np
from scipy import ndimage

from smelldiff.correction.gate import mean_flow_near

RECORD_SCHEMA = "smelldiff.correction_record"
RECORD_VERSION = 1
MAPS_FORMAT = "smelldiff.correction_maps"
MAPS_VERSION = 1


@dataclass
class StudyConfig:
    """What to simulate. Positions: a lattice of ``spacing`` m over the free space shifted by
    ``lattice_offset`` m in x and y, at least ``margin`` m from walls and obstacles, at height
    ``z``; every inlet setting sees the same positions (the split is by position). ``maps``: keep
    each configuration's maps (they do not change its record). Settings live in conf/study/
    (:func:`study_config`)."""

    world: str
    inlets: list[float]
    spacing: float
    margin: float
    z: float
    gas: str
    physics: str
    obstacle_mode: str
    dt: float
    averaging: dict
    sweep: dict
    lane_spacing: float
    smoothing_sigma: float  # m, for the smoothed peaks
    flow: dict | str  # BuiltinFlow settings besides the inlet speed, or a conf/flow/ entry's name
    seed: int
    lattice_offset: float  # m
    maps: bool
    local_look: dict | None  # LocalLookConfig settings of a second look around the sweep's smoothed peak

    def __post_init__(self):
        if not isinstance(self.flow, (Mapping, str)):  # e.g. a {_target_: ...} node Hydra already instantiated
            raise ValueError(f"study flow must name a conf/flow/ entry (e.g. 'openfoam') or hold BuiltinFlow "
                             f"settings, got {type(self.flow).__name__}")
        if self.physics not in ("filament", "mean_field"):
            raise ValueError(f"study physics must be 'filament' or 'mean_field', got {self.physics!r}")
        if self.local_look is not None:
            from smelldiff.sensing.local_look import LocalLookConfig

            if self.physics != "filament":
                raise ValueError(f"a second look (local_look) needs the filament physics, got {self.physics!r}")
            fields = LocalLookConfig.__dataclass_fields__.values()
            known = {f.name for f in fields}
            needed = {f.name for f in fields if f.default is MISSING}
            if not isinstance(self.local_look, Mapping) or not needed <= set(self.local_look) <= known:
                raise ValueError(f"study local_look must map each of {sorted(needed)} to a value (and may set "
                                 f"{sorted(known - needed)}), got {self.local_look!r}")
            LocalLookConfig(**self.local_look)
        if self.spacing <= 0 or self.margin < 0 or not self.inlets or min(self.inlets) <= 0:
            raise ValueError(f"study needs spacing > 0, margin >= 0 and positive inlet speeds, got spacing "
                             f"{self.spacing}, margin {self.margin}, inlets {self.inlets}")

    def key(self) -> str:
        """Hash of everything that changes a record (the out folder must match it); ``maps`` does
        not, and a zero ``lattice_offset`` hashes as the unshifted lattice always has."""
        d = asdict(self)
        del d["maps"]
        if d["lattice_offset"] == 0:
            del d["lattice_offset"]
        if d["local_look"] is None:
            del d["local_look"]
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]


def study_folder(study_dir: str | Path, config: StudyConfig) -> Path:
    """Where a study of ``config`` lives under ``study_dir``: ``<world>_<key>``."""
    return Path(study_dir) / f"{config.world}_{config.key()}"


def study_config(name: str = "reference_room", **overrides) -> StudyConfig:
    """conf/study/<name>.yaml as a StudyConfig, with ``overrides`` applied."""
    from smelldiff.config_files import build_entry

    return build_entry("study", name, overrides)


def source_positions(config: StudyConfig) -> np.ndarray:
    """(N, 3) lattice positions in free space, ``margin`` m clear of walls and obstacles."""
    from smelldiff.world.room import load_room

    room = load_room(config.world)
    size = np.asarray(room.size[:2], dtype=float)
    first = config.spacing + config.lattice_offset
    xs = np.arange(first, size[0] - config.margin + 1e-9, config.spacing)
    ys = np.arange(first, size[1] - config.margin + 1e-9, config.spacing)
    pts = np.array([(x, y) for x in xs for y in ys if x >= config.margin and y >= config.margin])
    boxes = room.boxes(planar=True)  # (M, 2, 2)
    inside = np.zeros(len(pts), dtype=bool)
    for lo, hi in boxes:
        inside |= np.all((pts >= lo - config.margin) & (pts <= hi + config.margin), axis=1)
    pts = pts[~inside]
    return np.column_stack([pts, np.full(len(pts), config.z)])


def config_id(inlet: float, source) -> str:
    return f"v{inlet:.3f}_x{source[0]:.3f}_y{source[1]:.3f}"


def position_hash(source) -> int:
    """A stable integer per source position (rounded to 1 mm): the split key."""
    return zlib.crc32(f"{round(float(source[0]), 3):.3f},{round(float(source[1]), 3):.3f}".encode())


def _peak(values: np.ndarray, grid, valid: np.ndarray | None = None) -> list[float]:
    v = np.where(valid, values, -np.inf) if valid is not None else values
    idx = np.unravel_index(int(np.argmax(v)), v.shape)
    return [float(c) for c in grid.centre_of(np.array(idx))]


def flow_backend(settings: dict | str, speed: float):
    """The flow backend of a study at one inlet speed: ``settings`` names a conf/flow/ entry (e.g.
    ``openfoam``; an unknown name lists the known ones), or holds BuiltinFlow keyword arguments
    (``{}``: its defaults)."""
    from smelldiff.config_files import build_entry
    from smelldiff.flow.backends import BuiltinFlow

    if isinstance(settings, str):
        return build_entry("flow", settings, {"speed": speed})
    return BuiltinFlow(speed=speed, **settings)


class _Worker:
    """Per-process state: the room, one flow and domain per inlet, the sweep path."""

    def __init__(self, config: StudyConfig):
        from smelldiff.dispersion.domain import DispersionDomain
        from smelldiff.world.coverage import serpentine_path
        from smelldiff.world.room import load_room

        self.config = config
        self.room = load_room(config.world)
        self.flows = {v: flow_backend(config.flow, v).solve(self.room) for v in config.inlets}
        self.domains = {v: DispersionDomain.build(self.room, f) for v, f in self.flows.items()}
        self.path = serpentine_path(self.room, lane_spacing=config.lane_spacing)
        self.solvers: dict = {}

    def run(self, inlet: float, source: np.ndarray) -> tuple[dict, dict]:
        """The record of one configuration and its maps (float32 sweep mean, visited mask, plane)."""
        from smelldiff.dispersion.filaments import FilamentConfig
        from smelldiff.dispersion.scene import AveragingConfig, mean_field_plane, time_averaged_plane
        from smelldiff.sensing.local_look import LocalLookConfig
        from smelldiff.sensing.sweep import SweepConfig, fast_sweep, run_sweep
        from smelldiff.world.occupancy import PlanningMaps

        cfg = self.config
        cid = config_id(inlet, source)
        seed = int(np.random.SeedSequence([cfg.seed, zlib.crc32(cid.encode())]).generate_state(1)[0])
        domain, flow = self.domains[inlet], self.flows[inlet]
        filament = FilamentConfig(dt=cfg.dt, obstacle_mode=cfg.obstacle_mode)
        grid = domain.grid.planar()
        look = None if cfg.local_look is None else LocalLookConfig(**cfg.local_look)
        looked, sweep_peaks = None, {}

        def centre(sweeps: dict) -> list[float]:  # the look goes to the sweep's smoothed peak, found once
            sweep_peaks.update(self._sweep_peaks(sweeps[cfg.gas]))
            return sweep_peaks["sweep_smoothed"]

        if cfg.physics == "filament":
            plane = time_averaged_plane(domain, cfg.gas, source, filament, AveragingConfig(z=cfg.z, **cfg.averaging),
                                        seed, cache=False).values
            sweeps, trace = run_sweep(domain, {cfg.gas: source[None]}, self.path, SweepConfig(**cfg.sweep), filament,
                                      seed, look, None if look is None else centre)
            looked = None if look is None else trace["looked"][cfg.gas]
        else:
            f, self.solvers[inlet] = mean_field_plane(domain, cfg.gas, source[None], filament, z=cfg.z,
                                                      solver=self.solvers.get(inlet))
            plane = f.values
            sweeps = fast_sweep({cfg.gas: f}, self.path, PlanningMaps(self.room), SweepConfig(**cfg.sweep))
        sweep = sweeps[cfg.gas]
        smooth_field = ndimage.gaussian_filter(plane, cfg.smoothing_sigma / grid.resolution, mode="nearest")
        peaks = {"field_raw": _peak(plane, grid, flow.fluid),
                 "field_smoothed": _peak(smooth_field, grid, flow.fluid), **(sweep_peaks or self._sweep_peaks(sweep))}
        seen = sweep if looked is None else looked  # the maps hold every reading; the peaks are the sweep's
        maps = {"sweep": seen.mean.astype(np.float32), "observed": seen.observed,
                "field": plane.astype(np.float32)}
        extra = {} if looked is None else {"look_stations": int(looked.meta["look_stations"])}
        return {"schema": RECORD_SCHEMA, "version": RECORD_VERSION, "study_key": cfg.key(), "id": cid,
                "world": cfg.world, "inlet": float(inlet), "source": [float(c) for c in source],
                "position_hash": position_hash(source), "physics": cfg.physics, "obstacle_mode": cfg.obstacle_mode,
                "seed": seed, "peaks": peaks, "peak_ppm": float(plane.max()),
                "flow": {"source": mean_flow_near(flow, source),
                         **{k: mean_flow_near(flow, p) for k, p in peaks.items()}}} | extra, maps

    def _sweep_peaks(self, sweep) -> dict[str, list[float]]:
        """The sweep map's raw maximum over its visited cells and its smoothed peak (m)."""
        from smelldiff.mapping.zones import ZoneConfig, extract_zones

        zones, _ = extract_zones(sweep, ZoneConfig(sigma=self.config.smoothing_sigma))
        raw = _peak(sweep.mean, sweep.grid, sweep.observed)
        return {"sweep_raw": raw, "sweep_smoothed": [float(c) for c in zones[0].peak_position] if zones else raw}


_WORKER: _Worker | None = None


def _init(config: StudyConfig) -> None:
    global _WORKER
    _WORKER = _Worker(config)


def _run_one(job: tuple[float, list[float], str]) -> str:
    inlet, source, out = job
    record, maps = _WORKER.run(inlet, np.asarray(source, dtype=float))
    if _WORKER.config.maps:  # before the record: a record on disk implies its maps
        from smelldiff.versioned_files import write_npz

        header = {"format": MAPS_FORMAT, "version": MAPS_VERSION, "id": record["id"], "study_key": record["study_key"]}
        write_npz(Path(out) / f"{record['id']}.npz", maps, header)
    path = Path(out) / f"{record['id']}.json"
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(record, indent=1))
    os.replace(tmp, path)  # atomic: a record on disk is always complete
    return record["id"]


def generate_study(config: StudyConfig, out_dir: str | Path, workers: int = 1, progress: bool = True) -> list[dict]:
    """Simulate every missing configuration into ``<out_dir>/records`` and return all records.

    A folder made by another configuration is refused (its ``study.json`` key differs)."""
    out_dir = Path(out_dir)
    records_dir = out_dir / "records"
    records_dir.mkdir(parents=True, exist_ok=True)
    meta = out_dir / "study.json"
    if meta.exists():
        old = json.loads(meta.read_text())
        if old.get("key") != config.key():
            raise ValueError(f"{out_dir} holds a study of another configuration (key {old.get('key')} vs "
                             f"{config.key()}); use another folder or delete it")
    else:
        meta.write_text(json.dumps({"key": config.key(), "config": asdict(config)}, indent=1))
    for tmp in records_dir.glob("*.tmp"):
        tmp.unlink()  # a write that was cut off
    positions = source_positions(config)
    def missing(cid: str) -> bool:
        return not (records_dir / f"{cid}.json").exists() or (config.maps and not (records_dir / f"{cid}.npz").exists())

    jobs = [(float(v), [float(c) for c in s], str(records_dir)) for v in config.inlets for s in positions
            if missing(config_id(v, s))]
    if jobs:
        from tqdm import tqdm

        _init(config)  # solves (and caches) each inlet's flow once, before any worker starts
        bar = tqdm(total=len(jobs), desc=f"study {config.world} ({config.physics})", disable=not progress)
        if workers <= 1:
            for job in jobs:
                _run_one(job)
                bar.update()
        else:
            with ProcessPoolExecutor(workers, initializer=_init, initargs=(config,)) as pool:
                for _ in pool.map(_run_one, jobs, chunksize=4):
                    bar.update()
        bar.close()
    return load_records(out_dir, config)


def load_records(out_dir: str | Path, config: StudyConfig | None = None) -> list[dict]:
    """Every record of a study folder, sorted by id (a damaged record is an error naming it)."""
    out = []
    for path in sorted((Path(out_dir) / "records").glob("*.json")):
        try:
            rec = json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise ValueError(f"study record {path} is damaged ({e}); delete it and rerun the study") from None
        if rec.get("schema") != RECORD_SCHEMA or rec.get("version") != RECORD_VERSION:
            raise ValueError(f"{path} is not a version-{RECORD_VERSION} study record")
        if config is not None and rec.get("study_key") != config.key():
            raise ValueError(f"{path} comes from another study configuration")
        out.append(rec)
    return out


class StudyMapsError(ValueError):
    """A study's maps are missing or damaged."""


def load_maps(out_dir: str | Path, ids: list[str], config: StudyConfig) -> dict[str, np.ndarray]:
    """Stacked maps of the records ``ids``: ``sweep`` and ``field`` (N, ny, nx) float32 and
    ``observed`` (N, ny, nx) bool (a missing or damaged file is an error naming it)."""
    from smelldiff.versioned_files import read_npz

    stacks: dict[str, list] = {"sweep": [], "observed": [], "field": []}
    for cid in ids:
        path = Path(out_dir) / "records" / f"{cid}.npz"
        if not path.exists():
            raise StudyMapsError(f"{path}: no maps for this record; rerun the study with maps: true")
        header, arrays = read_npz(path, MAPS_FORMAT, MAPS_VERSION, tuple(stacks), StudyMapsError, "study maps")
        if header.get("study_key") != config.key():
            raise StudyMapsError(f"{path} comes from another study configuration")
        for k in stacks:
            stacks[k].append(arrays[k])
    return {k: np.stack(v) for k, v in stacks.items()}
