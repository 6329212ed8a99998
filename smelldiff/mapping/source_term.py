"""Source-term estimation from every reading of a sweep: a posterior over the leak's position.

Forward model (Keats, Yee and Lien, 2007, forward tabulation): the room's steady mean field
(:mod:`smelldiff.dispersion.mean_field`) is linear in the release rate q, so the time-averaged
concentration at a receptor r is c(r) = q G(r | s). G is tabulated by one back-substitution of
the factorised operator per candidate cell of the mean-field grid at each candidate source height
(several at once on several threads), and sampled at the room's 2-D cell centres at the sensor
height: :class:`SourceReceptorModel`, a (candidates, ny, nx) table, computed from the room's own
flow at mission time. The
domain may end at a ``lid`` below the ceiling: over the distances a sweep reads, a plume spreads
vertically by about sqrt(2 K x / U) (0.4 m after 10 m at 0.5 m/s), so the air above carries
little of what the sensor sees, and each solve costs far less. A source between candidate cells
is, by linearity, the bilinear blend of its neighbours' columns, so the posterior lives on the
room's finer 2-D cells.

The leak's height is unknown, and the mean field's constant buoyant drift cannot follow a heavy
gas that slumps to the floor within a second of its release and then spreads along it: such a
plume looks, from the sensor, like a release near the floor. So the candidates stand at several
``heights`` and the posterior is marginalised over them (a uniform prior over heights).

Likelihood: the readings y_j are the sweep map's mean per visited cell. One sweep sees a
turbulent plume (zeros inside it, spikes outside the mean), and the mean field is not the
filament model, so the error is multiplicative: log(y_j + f) = log(q G_j(s) + f) + e_j with e_j ~
N(0, sigma^2) and f a detection floor (``floor`` x the largest reading). ``sigma`` is the spread
of that residual at the true source, measured on simulations (the ``source_inference`` suite's
training split), not guessed. q is profiled out on a log grid around each candidate's own scale
(searched coarse to fine). Readings along a lane are correlated over a plume's puff length, so the
log-likelihood is divided by ``temperature`` (calibrated so that the ``credible`` region covers
the true source at its nominal rate on the training split). The posterior (uniform prior over
free cells) gives the mode, the mean, the covariance and the credible region (the smallest set of
cells holding ``credible`` of the mass).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy import sparse

from smelldiff.cache import cached, config_key
from smelldiff.dispersion.domain import FREE, DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.dispersion.gases import get_gas
from smelldiff.dispersion.mean_field import MeanFieldSolver, matched_diffusivity, representative_drift
from smelldiff.sensing.sweep_map import SweepMap
from smelldiff.versioned_files import read_npz, write_npz
from smelldiff.world.grid import Grid

RECEPTOR_FLOOR = 1e-4  # readings below this share of the largest response and reading are left out
MODEL_FORMAT = "smelldiff.source_receptor_model"
MODEL_VERSION = 1
CACHE_VERSION = 1


class SourceModelFileError(ValueError):
    """A source-receptor model file that is missing, corrupt or of another format."""


class NoEvidenceError(ValueError):
    """A sweep with no reading above zero: nothing to infer a source from."""


@dataclass(frozen=True)
class SourceTermConfig:
    """Settings of the forward model and the likelihood (conf/mission/ holds the deployed ones)."""

    heights: tuple[float, ...] = (0.3, 0.5, 0.7)  # m, candidate source heights (marginalised)
    sensor_height: float = 0.5  # m, the sweep's sensor height
    coarsen: int = 2  # mean-field cells are this many room cells wide
    drift_age: float = 30.0  # s, filament age of the mean field's buoyant drift
    lid: float | None = 1.6  # m: the forward model's domain ends here (no-flux lid); None: the ceiling
    # the mean field's scheme: upwind | linear_upwind (smelldiff.dispersion.mean_field); linear_upwind's own
    # calibration is sigma 0.0498, temperature 20.14 (results/source_inference_linear_upwind/chosen.md)
    advection: str = "upwind"
    # floor, sigma and temperature: chosen and measured on the reference room study's training split
    # (python eval.py suite=source_inference; results/source_inference/chosen.md): sigma x sigma x
    # temperature = 0.2, the smallest tempering whose 90 % credible region covers 90 % of the sources
    sigma: float = 0.0595  # sd of log(reading + f) - log(prediction + f) at the true source (measured)
    floor: float = 0.5  # f as a fraction of the sweep's largest reading
    temperature: float = 56.5  # log-likelihood divisor for correlated readings (calibrated coverage)
    credible: float = 0.9  # mass of the credible region
    rate_decades: tuple[float, float] = (-1.0, 2.0)  # q grid around each candidate's scale, log10
    rate_steps: int = 46
    rate_stride: int = 3  # the q search's first pass takes every this-many steps (1: every step, one pass)

    def __post_init__(self):
        if self.sigma <= 0 or self.temperature <= 0 or not 0 < self.credible < 1 or self.floor <= 0:
            raise ValueError(f"source-term settings need sigma > 0, temperature > 0, floor > 0 and credible in "
                             f"(0, 1), got {self.sigma}, {self.temperature}, {self.floor}, {self.credible}")
        if int(self.coarsen) != self.coarsen or self.coarsen < 1 or self.rate_steps < 2 or self.rate_stride < 1 \
                or int(self.rate_stride) != self.rate_stride:
            raise ValueError(f"coarsen must be a whole number >= 1, rate_steps >= 2 and rate_stride >= 1, got "
                             f"{self.coarsen}, {self.rate_steps}, {self.rate_stride}")

    def forward_key(self) -> dict:
        """The settings that change the forward model (the rest only change the likelihood)."""
        key = {k: getattr(self, k) for k in ("heights", "sensor_height", "coarsen", "drift_age", "lid")}
        if self.advection != "upwind":  # first order keeps the key it had before the choice (caches stay valid)
            key["advection"] = self.advection
        return key


@dataclass
class SourceReceptorModel:
    """G for one (room, flow, gas): ``table`` (M, ny, nx) float32, ppm at the room's 2-D cell centres
    at the sensor height per unit release (1 ppm m^3/s) in candidate cell m; ``cells`` (M, 3)
    [iz, iy, ix] of the candidates on ``solver_grid`` (the mean field's 3-D grid; one layer per
    candidate height); ``free`` (ny, nx) room cells a source may occupy (free at the sensor height)."""

    grid: Grid
    solver_grid: Grid
    cells: np.ndarray
    table: np.ndarray
    free: np.ndarray
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        self.row = -np.ones(self.solver_grid.shape, dtype=np.int64)
        self.row[tuple(self.cells.T)] = np.arange(len(self.cells))
        self.layers = np.unique(self.cells[:, 0])

    def blend(self, positions: np.ndarray, layer: int) -> tuple[sparse.csr_matrix, np.ndarray]:
        """Bilinear weights (C, M) over the candidate cells of solver layer ``layer`` for sources at
        ``positions`` (C, 2) m, renormalised over the neighbours that are candidates, and which
        positions have any (C,) bool."""
        g = self.solver_grid.planar()
        u = np.clip(g.continuous_index(positions), 0.0, np.asarray(g.shape, dtype=float) - 1.0)
        base = np.minimum(np.floor(u).astype(np.int64), np.maximum(np.asarray(g.shape) - 2, 0))
        frac = u - base
        rows, cols, vals = [], [], []
        for dy in (0, 1):
            for dx in (0, 1):
                iy = np.minimum(base[:, 0] + dy, g.shape[0] - 1)
                ix = np.minimum(base[:, 1] + dx, g.shape[1] - 1)
                w = (frac[:, 0] if dy else 1 - frac[:, 0]) * (frac[:, 1] if dx else 1 - frac[:, 1])
                r = self.row[layer, iy, ix]
                ok = (r >= 0) & (w > 0)
                rows.append(np.flatnonzero(ok))
                cols.append(r[ok])
                vals.append(w[ok])
        w = sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                              shape=(len(positions), len(self.cells)))
        w.sum_duplicates()
        total = np.asarray(w.sum(axis=1)).ravel()
        ok = total > 1e-9
        w = sparse.diags(np.where(ok, 1.0 / np.where(ok, total, 1.0), 0.0)) @ w
        return w.tocsr(), ok

    def responses(self, positions: np.ndarray, observed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """G (H, C, N) at the ``observed`` (ny, nx) cells for unit sources at ``positions`` (C, 2) m at
        each candidate height, and which of them the model covers (H, C) bool."""
        table = self.table[:, observed].astype(np.float64)
        out = [self.blend(positions, int(k)) for k in self.layers]
        return np.stack([np.asarray(w @ table) for w, _ in out]), np.stack([ok for _, ok in out])

    def save(self, path) -> object:
        header = {"format": MODEL_FORMAT, "version": MODEL_VERSION, "resolution": self.grid.resolution,
                  "shape": list(self.grid.shape), "solver_resolution": self.solver_grid.resolution,
                  "solver_shape": list(self.solver_grid.shape), "meta": self.meta}
        return write_npz(path, {"cells": self.cells, "table": self.table, "free": self.free}, header)


def load_source_model(path) -> SourceReceptorModel:
    header, a = read_npz(path, MODEL_FORMAT, MODEL_VERSION, ("cells", "table", "free"), SourceModelFileError,
                         "source-receptor model")
    try:
        grid = Grid(float(header["resolution"]), tuple(int(n) for n in header["shape"]))
        solver = Grid(float(header["solver_resolution"]), tuple(int(n) for n in header["solver_shape"]))
    except (KeyError, TypeError, ValueError) as err:
        raise SourceModelFileError(f"{path}: bad header ({err})") from None
    cells, table, free = a["cells"], a["table"], a["free"]
    shapes_ok = table.ndim == 3 and table.shape[1:] == grid.shape and free.shape == grid.shape
    cells_ok = cells.shape == (len(table), 3) and (not len(cells) or (cells.min() >= 0 and
                                                                      np.all(cells.max(0) < solver.shape)))
    if not (shapes_ok and cells_ok):
        raise SourceModelFileError(f"{path}: arrays do not match the header grids {grid.shape} / {solver.shape}")
    return SourceReceptorModel(grid, solver, cells.astype(np.int64), table, free.astype(bool), header.get("meta", {}))


_SOLVERS: OrderedDict = OrderedDict()  # the last few factorised operators (a mission extends its models)
_SOLVERS_LOCK = threading.Lock()  # gases may be inferred on several threads
SOLVERS_KEPT = 3


def forget_forward_solvers() -> None:
    """Empty the in-memory store of factorised operators (the next model factorises its own)."""
    with _SOLVERS_LOCK:
        _SOLVERS.clear()


def forward_solver(domain: DispersionDomain, gas: str, filament: FilamentConfig,
                   config: SourceTermConfig) -> MeanFieldSolver:
    """The factorised mean-field operator of ``gas`` in ``domain`` below the lid; the last
    ``SOLVERS_KEPT`` stay in memory, so extending a model does not factorise again."""
    key = config_key(domain.content_hash(), gas, asdict(filament), config.forward_key())
    with _SOLVERS_LOCK:
        if key in _SOLVERS:
            _SOLVERS.move_to_end(key)
            return _SOLVERS[key]
    g = get_gas(gas)
    solver = MeanFieldSolver.for_domain(_below_lid(domain, config), matched_diffusivity(filament),
                                        representative_drift(filament, g.specific_gravity, config.drift_age),
                                        config.coarsen, config.advection)
    with _SOLVERS_LOCK:
        _SOLVERS[key] = solver
        while len(_SOLVERS) > SOLVERS_KEPT:
            _SOLVERS.popitem(last=False)
    return solver


@contextmanager
def worker_threads(threads: int):
    """A pool of ``threads`` worker threads for the forward model's solves and likelihoods, with
    BLAS held to one thread while it runs when there are several workers: SuperLU's solves call
    BLAS, and a multi-threaded BLAS inside each worker oversubscribes the cores (measured: the
    arena mission's inference 4.5 times slower on 2 cores)."""
    from concurrent.futures import ThreadPoolExecutor

    from threadpoolctl import threadpool_limits

    with threadpool_limits(1 if threads > 1 else None), ThreadPoolExecutor(threads) as pool:
        yield pool


def source_receptor_model(domain: DispersionDomain, gas: str, filament: FilamentConfig = FilamentConfig(),
                          config: SourceTermConfig = SourceTermConfig(), region: np.ndarray | None = None,
                          cache: bool = True, progress: bool = False, threads: int = 1,
                          base: SourceReceptorModel | None = None, lattice: int = 1) -> SourceReceptorModel:
    """The forward model of ``gas`` in ``domain``'s room and flow, its candidates the free mean-field
    cells at each candidate height (within ``region``, a (ny, nx) bool mask of room cells, if given;
    with ``lattice`` k > 1 only every k-th cell along y and x, a coarse first pass).

    Cached on disk by (room, flow, gas, filament, forward settings, region) when ``cache``.
    ``threads`` back-substitutions run at once. ``base``, a model of the same room, flow, gas and
    settings over other candidates, keeps its columns: only the new candidates are solved."""
    get_gas(gas)  # an unknown gas fails here, before any work
    grid2 = domain.grid.planar()
    if region is not None and np.shape(region) != grid2.shape:
        raise ValueError(f"source region must be a {grid2.shape} mask of room cells, got shape {np.shape(region)}")
    if int(threads) != threads or threads < 1 or int(lattice) != lattice or lattice < 1:
        raise ValueError(f"source model threads and lattice must be whole numbers >= 1, got {threads!r}, {lattice!r}")
    settings = {"gas": gas, "filament": asdict(filament), **config.forward_key(), "version": CACHE_VERSION,
                "region": None if region is None else config_key(np.flatnonzero(region).tolist())}
    same = [k for k in settings if k != "region"]
    if base is not None and (base.meta.get("room_hash") != domain.room.content_hash() or
                             config_key([base.meta.get(k) for k in same]) != config_key([settings[k] for k in same])):
        raise ValueError("the base source model is of another room, flow, gas or forward setting")

    def compute() -> SourceReceptorModel:
        from tqdm import tqdm

        solver = forward_solver(domain, gas, filament, config)
        sg = solver.grid
        layers = sorted({min(int(h / sg.resolution), sg.shape[0] - 1) for h in config.heights})
        free = solver.kind[layers] == FREE
        if region is not None:
            c = config.coarsen
            free &= np.asarray(region, dtype=bool).reshape(sg.shape[1], c, sg.shape[2], c).any(axis=(1, 3))
        if lattice > 1:
            free[:, np.arange(sg.shape[1]) % lattice != 0, :] = False
            free[:, :, np.arange(sg.shape[2]) % lattice != 0] = False
        cells = np.argwhere(free)
        cells[:, 0] = np.asarray(layers)[cells[:, 0]]
        if base is not None:
            known = np.zeros(sg.shape, dtype=bool)
            known[tuple(base.cells.T)] = True
            cells = cells[~known[tuple(cells.T)]]
        if not len(cells) and base is None:
            raise ValueError(f"no free mean-field cell at the candidate heights {list(config.heights)} m"
                             + ("" if region is None else " within the search region"))
        if base is not None and not len(cells):
            return base
        plane = solver.plane_operator(config.sensor_height)
        kept = 0 if base is None else len(base.cells)
        table = np.empty((kept + len(cells),) + grid2.shape, dtype=np.float32)
        if base is not None:
            table[:kept] = base.table
        chunk = 64

        def fill(start: int) -> None:
            block = cells[start : start + chunk]
            values = plane @ solver.unit_solutions(block)
            if not solver.bounded:  # undershoots behind steep fronts: no response is negative
                np.maximum(values, 0.0, out=values)
            table[kept + start : kept + start + len(block)] = values.T.reshape((len(block),) + grid2.shape)

        with worker_threads(int(threads)) as pool:
            list(tqdm(pool.map(fill, range(0, len(cells), chunk)), total=-(-len(cells) // chunk),
                      desc=f"forward model {gas}", disable=not progress))
        if base is not None:
            cells = np.concatenate([base.cells, cells])
        fiz = min(int(config.sensor_height / domain.grid.resolution), domain.grid.shape[0] - 1)
        meta = {**settings, "room": domain.room.name, "room_hash": domain.room.content_hash(),
                "candidates": int(len(cells))}
        return SourceReceptorModel(grid2, sg, cells, table, domain.kind[fiz] == FREE, meta)

    if base is not None or lattice > 1:  # an extension or a coarse pass is particular to one sweep: not cached
        return compute()
    return cached("source_model", config_key(domain.content_hash(), settings), compute, load_source_model, cache)


def _below_lid(domain: DispersionDomain, config: SourceTermConfig) -> DispersionDomain:
    """``domain`` cut at ``config.lid`` (rounded up to whole mean-field cells), or itself when there
    is no lid or the room is no taller."""
    step = domain.grid.resolution * config.coarsen
    if config.lid is None or config.lid >= domain.grid.shape[0] * domain.grid.resolution - 1e-9:
        return domain
    if config.lid <= max(config.heights):
        raise ValueError(f"source-model lid {config.lid} m must lie above the source heights {list(config.heights)} m")
    layers = int(np.ceil(config.lid / step - 1e-9)) * config.coarsen
    grid = Grid(domain.grid.resolution, (layers,) + domain.grid.shape[1:])
    return DispersionDomain(domain.room, grid, domain.kind[:layers], domain.wind[:layers])


@dataclass
class SourcePosterior:
    """Posterior over candidate positions (C, 2) m with ``probability`` (C,); ``mode`` and ``mean``
    (2,) m, ``covariance`` (2, 2) m^2, ``rate`` the profiled release at the mode (ppm m^3/s),
    ``region`` the credible region's cells (K, 2) m and ``radius`` the distance from the mode
    within which ``credible`` of the mass lies (m)."""

    gas: str
    candidates: np.ndarray
    probability: np.ndarray
    mode: np.ndarray
    mean: np.ndarray
    covariance: np.ndarray
    rate: float
    region: np.ndarray
    radius: float
    credible: float
    readings: int
    cell_area: float  # m^2 of one candidate cell

    def spread(self) -> float:
        """sqrt of the covariance's largest eigenvalue, m."""
        return float(np.sqrt(max(np.linalg.eigvalsh(self.covariance).max(), 0.0)))

    def summary(self) -> dict:
        """JSON-ready: mode, mean, covariance, spread, credible radius and region area."""
        area = len(self.region) * self.cell_area
        return {"gas": self.gas, "mode": self.mode.tolist(), "mean": self.mean.tolist(),
                "covariance": self.covariance.tolist(), "spread_m": self.spread(), "rate": self.rate,
                "credible": self.credible, "credible_radius_m": self.radius, "credible_area_m2": area,
                "readings": self.readings}


LIKELIHOOD_BLOCK = 64  # candidates a likelihood block evaluates together (keeps its (B, N) arrays small)


def _log_likelihood(y: np.ndarray, g: np.ndarray, config: SourceTermConfig, threads: int = 1
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Profiled log-likelihood (C,) of readings ``y`` (N,) under unit responses ``g`` (C, N), and the
    maximising rate (C,) on the q grid, ``threads`` blocks of candidates at once.

    The grid is searched in two passes: every ``rate_stride``-th step (and the last), then the steps
    between the best one's neighbours. That is the whole grid's minimum wherever the squared error
    has one basin along q (each reading's term has one; they disagree only when the model is badly
    wrong somewhere), at 20 of the 46 evaluations with a stride of 3; each evaluated step's error is
    the same number the whole grid would compute. A stride of 1 searches every step."""
    f = config.floor * float(y.max())
    ly = np.log(y + f)
    n_q = config.rate_steps
    steps = 10.0 ** np.linspace(*config.rate_decades, n_q)
    stride = int(config.rate_stride)
    first = np.unique(np.r_[np.arange(0, n_q, stride), n_q - 1])
    out, rate = np.empty(len(g)), np.empty(len(g))

    def sse(gb: np.ndarray, q: np.ndarray) -> np.ndarray:  # (B,) squared log errors at rates q (B,)
        return ((ly[None, :] - np.log(q[:, None] * gb + f)) ** 2).sum(axis=1)

    def block(start: int) -> None:
        end = start + LIKELIHOOD_BLOCK
        gb = g[start:end]
        rows = np.arange(len(gb))
        q = (float(y.max()) / np.maximum(gb.max(axis=1), 1e-300))[:, None] * steps[None, :]
        err = np.full(q.shape, np.inf)
        for k in first:
            err[:, k] = sse(gb, q[:, k])
        centre = np.argmin(err, axis=1)
        for offset in range(1 - stride, stride):
            k = np.clip(centre + offset, 0, n_q - 1)
            todo = np.flatnonzero(np.isinf(err[rows, k]))
            if len(todo):
                err[todo, k[todo]] = sse(gb[todo], q[todo, k[todo]])
        best = np.argmin(err, axis=1)
        out[start:end] = -0.5 * err[rows, best] / config.sigma**2
        rate[start:end] = q[rows, best]

    starts = range(0, len(g), LIKELIHOOD_BLOCK)
    if threads > 1 and len(g) > LIKELIHOOD_BLOCK:  # numpy's loops release the GIL: the blocks run side by side
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(threads) as pool:  # no BLAS here: its thread limit is left alone
            list(pool.map(block, starts))
    else:
        for start in starts:
            block(start)
    return out, rate


def log_likelihood_map(sweep: SweepMap, model: SourceReceptorModel, config: SourceTermConfig = SourceTermConfig(),
                       candidates: np.ndarray | None = None, threads: int = 1
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, float]:
    """Candidate positions (C, 2) m, the profiled log-likelihood (H, C) at each candidate height
    (-inf where the model has no candidate), the maximising rates (H, C), the number of readings
    and the candidates' cell area (m^2).

    ``candidates`` (ny, nx) bool restricts the source to those room cells (default: every free cell
    the model covers); ``threads`` evaluate it. Raises :class:`NoEvidenceError` when no reading is
    above zero."""
    if sweep.grid.shape != model.grid.shape or abs(sweep.grid.resolution - model.grid.resolution) > 1e-12:
        raise ValueError(f"sweep grid {sweep.grid.shape} at {sweep.grid.resolution} m does not match the source "
                         f"model's {model.grid.shape} at {model.grid.resolution} m")
    observed = sweep.observed
    y = np.maximum(sweep.mean[observed], 0.0)
    if not len(y) or float(y.max()) <= 0:
        raise NoEvidenceError(f"the {sweep.gas} sweep has no reading above 0 ppm: no source to infer")
    allowed = model.free if candidates is None else model.free & np.asarray(candidates, dtype=bool)
    positions = model.grid.centre_of(np.argwhere(allowed))
    table = model.table[:, observed]
    # a reading that no candidate reaches and that saw (next to) nothing adds the same ~0 residual for
    # every candidate: only the others are compared, which in a large room is a small share
    reach = table.max(axis=0)
    used = (reach >= RECEPTOR_FLOOR * max(float(reach.max()), 1e-300)) | (y >= RECEPTOR_FLOOR * float(y.max()))
    table = table[:, used].astype(np.float64)
    blends = [model.blend(positions, int(k)) for k in model.layers]
    keep = np.any([ok for _, ok in blends], axis=0)
    if not keep.any():
        raise ValueError("no candidate source cell lies where the source model has candidates")
    log_l, rates = [], []
    for w, ok in blends:  # one candidate height at a time keeps the (C, N) responses small
        ll, rate = _log_likelihood(y[used], np.asarray(w[keep] @ table), config, threads)
        log_l.append(np.where(ok[keep], ll, -np.inf))
        rates.append(rate)
    return positions[keep], np.stack(log_l), np.stack(rates), int(len(y)), model.grid.resolution**2


def posterior(gas: str, positions: np.ndarray, log_l: np.ndarray, rates: np.ndarray, readings: int,
              cell_area: float, config: SourceTermConfig = SourceTermConfig()) -> SourcePosterior:
    """The tempered posterior of :func:`log_likelihood_map`'s output, marginalised over the heights."""
    log_p = log_l / config.temperature
    joint = np.exp(log_p - log_p.max())
    p = joint.sum(axis=0)
    p /= p.sum()
    best = int(np.argmax(p))
    mean = p @ positions
    d = positions - mean
    cov = (p[:, None] * d).T @ d
    order = np.argsort(-p)
    inside = order[: int(np.searchsorted(np.cumsum(p[order]), config.credible)) + 1]
    dist = np.linalg.norm(positions - positions[best], axis=1)
    by_dist = np.argsort(dist)
    radius = float(dist[by_dist[min(int(np.searchsorted(np.cumsum(p[by_dist]), config.credible)), len(p) - 1)]])
    return SourcePosterior(gas, positions, p, positions[best].copy(), mean, cov,
                           float(rates[int(np.argmax(joint[:, best])), best]), positions[inside], radius,
                           config.credible, readings, cell_area)


def infer_source(sweep: SweepMap, model: SourceReceptorModel, config: SourceTermConfig = SourceTermConfig(),
                 candidates: np.ndarray | None = None, threads: int = 1) -> SourcePosterior:
    """The posterior over the leak of ``sweep.gas`` from every visited cell of ``sweep`` (``candidates``
    and ``threads`` as :func:`log_likelihood_map`)."""
    return posterior(sweep.gas, *log_likelihood_map(sweep, model, config, candidates, threads), config)
