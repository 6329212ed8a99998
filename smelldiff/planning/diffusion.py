"""The diffusion planner: batched best-of-N proposals from a released denoiser, clearance guidance,
DDPM or DDIM sampling, selection, then projection and A* repair for deployment.

Selection rules: ``max_exposure`` (paper: maximum mean exposure among segment-valid raw
proposals; the one-sample arm is the first draw), ``first`` and ``shortest``. When no raw proposal
is segment-valid, the one with the fewest invalid segments is taken (then by the rule).
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

import numpy as np
import torch

from smelldiff.diffusion.guidance import ClearanceGuidance, Guidance, warm_up_guidance
from smelldiff.diffusion.inputs import PAPER_INPUTS, map_tensor
from smelldiff.diffusion.release import checkpoint_dir, load_release
from smelldiff.diffusion.sampling import apply_step, ddim_coefficients, ddpm_coefficients, sample_loop, timesteps
from smelldiff.diffusion.schedule import DDPMSchedule
from smelldiff.diffusion.step_backends import AUTO, STEP_BACKENDS, precision_of, resolve_backend
from smelldiff.planning.astar import AStarPlanner, check_endpoint
from smelldiff.planning.metrics import PathEvaluator
from smelldiff.planning.repair import RouteRepairer
from smelldiff.planning.result import PlanResult
from smelldiff.versioned_files import is_finite_number
from smelldiff.world.frame import from_normalised, to_normalised
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.paths import path_length
from smelldiff.world.segments import path_segment_validity

RULES = ("max_exposure", "first", "shortest")
MAX_SAMPLES = 1000  # proposals per request: beyond this a request takes minutes and gigabytes
MAX_EVALUATIONS = 200_000  # proposals x network evaluations each, per request (about a minute on one core)
BACKENDS = (AUTO, *STEP_BACKENDS)


def deploy_route(maps: PlanningMaps, raw: np.ndarray, margin: float = 0.0, cost: np.ndarray | None = None):
    """Projection and A* repair of a raw route (H, 2) m with plain A*'s cost and a keep-off
    ``margin`` m: (route or None, report, reason)."""
    cost = AStarPlanner().cost_map(maps, None) if cost is None else cost
    return RouteRepairer(maps, cost, margin).repair(raw)


@dataclass
class DiffusionPlanner:
    """Parameters: ``model`` (released checkpoint name under checkpoints/ or a folder), ``samples`` N,
    ``guidance`` (a :class:`~smelldiff.diffusion.guidance.Guidance`, ``conf/guidance/``; scale 0 =
    off), ``ddim_steps`` (None = DDPM over all steps, else
    that many evenly spaced steps; a release distilled for its own steps, metadata ``sampling_steps``,
    is sampled on them, and ``ddim_steps`` must be None or their count), ``eta`` (DDIM noise: 0
    deterministic DDIM; 1 is the ancestral DDPM sampler on the strided steps, Song et al. 2021, and
    is run with DDPM's posterior coefficients;
    :attr:`sampler` names the result), ``selection`` rule, ``seed``, ``repair`` (projection + A* repair),
    ``margin`` (m of keep-off room beyond the robot radius that the deployed route keeps where the
    map allows, :class:`~smelldiff.planning.repair.RouteRepairer`; 0 = the paper's repair), ``snap``,
    ``max_length_ratio`` (a deployed route longer than this many times plain A*'s between the same
    points is a failure, named as such; None: no check), ``backend``: where
    :func:`~smelldiff.diffusion.sampling.sample_loop` runs the step: ``torch``
    (eager, the reference), ``onnx`` (ONNX Runtime), ``compile`` (``torch.compile``), ``openvino``
    (OpenVINO, float32), ``openvino_bf16`` (OpenVINO with bfloat16 convolutions and products,
    where the CPU has them) or ``auto`` (``openvino_bf16`` where the CPU has bfloat16 units, else
    ``openvino``), every model and guidance; :attr:`backend_ran` (and a plan's info "backend")
    names the backend and precision that ran. All but ``openvino_bf16`` give the same
    samples up to float32 rounding (bfloat16: about a centimetre,
    :mod:`~smelldiff.diffusion.step_backends`); ``threads`` sets the thread count while sampling
    (and OpenVINO's inference threads, fixed when the planner is built)."""

    model: str = "v1"
    samples: int = 10
    guidance: Guidance = Guidance()
    ddim_steps: int | None = None
    eta: float = 0.0
    selection: str = "max_exposure"
    seed: int = 0
    repair: bool = True
    margin: float = 0.1  # m
    snap: bool = False
    name: str = "diffusion"
    threads: int | None = None
    backend: str = "torch"
    max_length_ratio: float | None = 2.0

    def __post_init__(self):
        self._repairer = (None, None, None)  # (maps, margin, RouteRepairer) of the last room planned in
        if not isinstance(self.guidance, Guidance):
            raise TypeError(f"guidance must be a Guidance (conf/guidance/; Guidance(scale=s) is the paper's at "
                            f"scale s, Guidance(scale=0) none), got {type(self.guidance).__name__}")
        if self.selection not in RULES:
            raise ValueError(f"selection must be one of {RULES}, got {self.selection!r}")
        if self.backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {self.backend!r}")
        if self.max_length_ratio is not None and not (is_finite_number(self.max_length_ratio)
                                                      and self.max_length_ratio >= 1.0):
            raise ValueError(f"max_length_ratio must be null or a number >= 1 (times A*'s length), "
                             f"got {self.max_length_ratio!r}")
        if not 1 <= self.samples <= MAX_SAMPLES:
            raise ValueError(f"samples must be between 1 and {MAX_SAMPLES}, got {self.samples}")
        if not (isinstance(self.eta, (int, float)) and not isinstance(self.eta, bool) and 0.0 <= self.eta <= 1.0):
            raise ValueError(f"eta must be in [0, 1] (0: deterministic DDIM, 1: DDPM's ancestral noise), "
                             f"got {self.eta!r}")
        net, meta = load_release(checkpoint_dir(self.model))
        self.net, self.meta = net, meta
        steps = int(meta["diffusion_steps"])
        self.student_steps = meta.get("sampling_steps")
        if self.student_steps is not None:
            if self.ddim_steps not in (None, len(self.student_steps)):
                raise ValueError(f"the {self.model} release is a student distilled for its {len(self.student_steps)} "
                                 f"steps {self.student_steps}; ddim_steps must be null or {len(self.student_steps)}, "
                                 f"got {self.ddim_steps}")
        elif self.ddim_steps is not None and not 1 <= self.ddim_steps <= steps:
            raise ValueError(f"ddim_steps must be between 1 and the {self.model} release's {steps} diffusion steps, "
                             f"got {self.ddim_steps}")
        self.schedule = DDPMSchedule(meta["diffusion_steps"], meta["beta_start"], meta["beta_end"])
        self.map_size = tuple(meta["map_size"])
        self.map_inputs = tuple(meta.get("map_inputs", PAPER_INPUTS))
        self.horizon = int(meta["network"].get("horizon", 32))
        self.check_work(self.samples)
        self.stepper = STEP_BACKENDS[resolve_backend(self.backend)](net, self.threads)
        self.backend_ran = f"{self.stepper.name} ({precision_of(self.stepper)})"

    def warm_up(self) -> None:
        """One untimed proposal batch (builds the backend's graphs, fills caches) and the guidance
        kernel compiled or loaded from numba's cache."""
        warm_up_guidance()
        z = torch.zeros(2)
        self._sample(z, z, torch.zeros(len(self.map_inputs), *self.map_size), self.samples,
                     torch.Generator().manual_seed(0), None)

    def _sample(self, start: torch.Tensor, goal: torch.Tensor, maps: torch.Tensor, n: int,
                generator: torch.Generator, guide: ClearanceGuidance | None) -> torch.Tensor:
        """``n`` samples (n, horizon, 2), normalised frame, for start/goal (2,) and maps (3, h, w)."""
        return sample_loop(self.stepper, self.schedule, start.expand(n, 2), goal.expand(n, 2), maps[None], self.horizon,
                           generator, self._steps(), self._step_fn(), guide,
                           map_index=torch.zeros(n, dtype=torch.long))

    def _steps(self) -> list[int]:
        """The sampler's descending step indices: a student's own (release metadata
        ``sampling_steps``), else ``ddim_steps`` evenly spaced ones (None: all)."""
        if self.student_steps is not None:
            return list(self.student_steps)
        return timesteps(self.schedule.n_steps, self.ddim_steps)

    @property
    def ancestral(self) -> bool:
        """Whether sampling is DDPM's ancestral step (all steps, or strided with eta 1; a student's
        steps are DDIM's, at ``eta``)."""
        return self.student_steps is None and (self.ddim_steps is None or self.eta == 1.0)

    @property
    def sampler(self) -> str:
        """``DDPM-64``, ``DDPM-16`` (strided ancestral: DDIM with eta 1), ``DDIM-8`` or ``DDIM-8 eta 0.5``."""
        n = len(self._steps())
        if self.ancestral:
            return f"DDPM-{n}"
        return f"DDIM-{n}" + (f" eta {self.eta:g}" if self.eta else "") + (
            " (distilled)" if self.student_steps is not None else "")

    def _step_fn(self):
        """The sampler's step: DDPM's posterior coefficients (ancestral) or DDIM's at ``eta``."""
        if self.ancestral:
            return lambda s, x, eps, t, tp: apply_step(ddpm_coefficients(s, t, tp), x, eps)
        return lambda s, x, eps, t, tp: apply_step(ddim_coefficients(s, t, tp, eta=self.eta), x, eps)

    def check_work(self, samples: int) -> None:
        """Refuse a request of more than :data:`MAX_EVALUATIONS` network evaluations."""
        if not 1 <= samples <= MAX_SAMPLES:
            raise ValueError(f"samples must be between 1 and {MAX_SAMPLES}, got {samples}")
        each = self.guidance.evaluations(self._steps(), self.schedule.n_steps)
        if samples * each > MAX_EVALUATIONS:
            raise ValueError(f"{samples} proposals x {each} network evaluations each (sampler {self.sampler}, "
                             f"guidance recurrence {self.guidance.recurrence}) is more than the {MAX_EVALUATIONS} "
                             "a request may ask for; use fewer samples or steps")

    def propose(self, maps: PlanningMaps, start, goal, concentration=None, auxiliary=None,
                samples: int | None = None, seed: int | None = None) -> tuple[np.ndarray, float]:
        """N raw proposals (N, horizon, 2) in m, and the sampling time in ms (denoising + guidance)."""
        n = self.samples if samples is None else samples
        self.check_work(n)
        grid = maps.grid
        zeros = np.zeros(grid.shape)
        c = zeros if concentration is None else concentration
        a = zeros if auxiliary is None else auxiliary
        m = map_tensor(c, a, maps.occupancy, self.map_size, self.map_inputs, grid.resolution)
        extent = grid.extent
        s = torch.tensor(to_normalised(start, extent), dtype=torch.float32)
        g = torch.tensor(to_normalised(goal, extent), dtype=torch.float32)
        guide = self.guidance.for_map(maps.clearance, grid, self.schedule.n_steps)
        gen = torch.Generator().manual_seed(self.seed if seed is None else seed)
        old = torch.get_num_threads()
        if self.threads:
            torch.set_num_threads(self.threads)
        try:
            t0 = time.perf_counter()
            x = self._sample(s, g, m, n, gen, guide)
            ms = (time.perf_counter() - t0) * 1e3
        finally:
            torch.set_num_threads(old)
        return from_normalised(x.numpy(), extent), ms

    def select(self, proposals: np.ndarray, maps: PlanningMaps, evaluator: PathEvaluator) -> tuple[int, dict]:
        r = maps.grid.resolution
        invalid = np.array([(~path_segment_validity(maps.inflated, r, p)).sum() for p in proposals])
        exposure = np.array([evaluator(p).exposure for p in proposals])
        length = np.array([path_length(p) for p in proposals])
        pool = np.flatnonzero(invalid == invalid.min())
        if self.selection == "first":
            best = 0
        elif self.selection == "shortest":
            best = int(pool[np.argmin(length[pool])])
        else:
            best = int(pool[np.argmax(exposure[pool])])
        return best, {"raw_valid_proposals": int((invalid == 0).sum()), "raw_invalid_segments": invalid.tolist()}

    def repairer(self, maps: PlanningMaps) -> RouteRepairer:
        """The repairer of ``maps`` (plain A*'s cost, the planner's keep-off margin), built once for
        the last maps planned on, so that routes in one room share its nearest-free-cell tables."""
        held, margin, repairer = self._repairer
        if held is not maps or margin != self.margin:
            repairer = RouteRepairer(maps, AStarPlanner().cost_map(maps, None), self.margin)
            self._repairer = (maps, self.margin, repairer)
        return repairer

    def deploy(self, maps: PlanningMaps, raw: np.ndarray):
        """Projection and A* repair of a raw route: (route or None, report, reason)."""
        return self.repairer(maps).repair(raw)

    def plan(self, maps: PlanningMaps, start, goal, concentration: np.ndarray | None = None,
             auxiliary: np.ndarray | None = None, samples: int | None = None, seed: int | None = None) -> PlanResult:
        """Plan with N proposals (``samples``/``seed`` override the planner's for this call); the
        result's path is the deployed (repaired) route."""
        start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
        s_cell, s_snap = check_endpoint("start", start, maps, self.snap)
        g_cell, g_snap = check_endpoint("goal", goal, maps, self.snap)
        if s_snap:
            start = maps.grid.centre_of(s_cell)
        if g_snap:
            goal = maps.grid.centre_of(g_cell)
        proposals, ms = self.propose(maps, start, goal, concentration, auxiliary, samples, seed)
        evaluator = PathEvaluator(maps, concentration)
        best, sel = self.select(proposals, maps, evaluator)
        raw = proposals[best]
        info = {"raw_path": raw.round(6).tolist(), "selected": best, "samples": len(proposals),
                "raw_valid": bool(sel["raw_invalid_segments"][best] == 0), **sel,
                "start_snapped": s_snap, "goal_snapped": g_snap, "model": self.model,
                "architecture": self.meta["architecture"], "guidance": self.guidance.scale,
                "guidance_settings": asdict(self.guidance), "ddim_steps": self.ddim_steps,
                "sampler": self.sampler, "backend": self.backend_ran}
        if not self.repair:
            return PlanResult(self.name, info["raw_valid"], "ok" if info["raw_valid"] else "raw route invalid",
                              raw, evaluator(raw), ms, info)
        t0 = time.perf_counter()
        cost = self.repairer(maps).cost  # plain A*'s: the repair's, and the length check's reference
        route, report, reason = self.deploy(maps, raw)
        info.update(projected_waypoints=report.projected, repaired_segments=report.invalid_continuous,
                    repaired_segments_grid_los=report.invalid_grid_los, segments=report.segments,
                    margin_repaired_segments=report.margin_repaired,
                    repair_ms=(time.perf_counter() - t0) * 1e3)
        if route is None:
            return PlanResult(self.name, False, reason, raw, evaluator(raw), ms, info)
        metrics = evaluator(route)
        info["deployed_valid"] = bool(metrics.valid)  # the route itself, whatever its length
        if not metrics.valid:
            return PlanResult(self.name, False, "repaired route invalid", route, metrics, ms, info)
        status = "ok" if info["raw_valid_proposals"] else (
            f"ok, repaired: none of the {len(proposals)} raw proposals was valid")
        if self.max_length_ratio is not None:
            reference = AStarPlanner(snap=True).plan(maps, start, goal, cost=cost)
            if reference.success:
                ratio = metrics.length / max(reference.metrics.length, 1e-9)
                info.update(astar_length=reference.metrics.length, length_ratio=ratio)
                if ratio > self.max_length_ratio:
                    return PlanResult(self.name, False, f"route {metrics.length:.2f} m is {ratio:.2f} times A*'s "
                                      f"{reference.metrics.length:.2f} m, over max_length_ratio "
                                      f"{self.max_length_ratio}", route, metrics, ms, info)
        return PlanResult(self.name, True, status, route, metrics, ms, info)
