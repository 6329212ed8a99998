"""``source_inference`` (ours): source-term estimation on the reference room's geometry study.

The study (``conf/study/reference_room.yaml``: ethanol from 200 lattice positions at 0.1 / 0.5 /
1.0 m/s, our filament model, one e-nose sweep each) is read with its maps. The forward model is
computed from each inlet's solved flow (:mod:`smelldiff.mapping.source_term`); no pre-simulated
filament configuration enters it. Settings are chosen on the study's training split (position
hash below ``TRAIN_PERCENT``, as the correction analysis splits it) and reported on every split:

1. the detection floor f: the one of ``floors`` with the lowest training mean error of the mode;
2. sigma, the forward model's error: the median over training configurations of the residual
   sd of log(y + f) against log(q G + f) at the true source (rate and height fitted), measured
   twice, against the sweep (model error plus the plume's intermittency: what the likelihood
   needs) and against the time-averaged filament field (the mean field's own error);
3. the temperature: the smallest tempering T of ``temperatures`` (a divisor of the sigma = 1
   log-likelihood) whose ``credible`` region holds the true source (within half a cell) in at
   least that share of the training configurations; the deployed temperature is T / sigma^2.

Rows: the sweep's smoothed peak (the estimate the pipeline used before), the posterior mode and the
posterior mean, per split and inlet: mean, median, P90 and the share beyond 0.5 m.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from smelldiff.eval.correction.analysis import TRAIN_PERCENT
from smelldiff.eval.correction.study import StudyConfig, flow_backend, generate_study, load_maps, study_folder
from smelldiff.eval.error_figures import plot_error_cdfs
from smelldiff.eval.tables import markdown_table, write_csv, write_table
from smelldiff.mapping.source_term import (
    SourceTermConfig,
    _log_likelihood,
    log_likelihood_map,
    posterior,
    source_receptor_model,
)
from smelldiff.sensing.sweep_map import SweepMap

TARGET = {"mean": 0.30, "p90": 0.60}  # m, the mission issue's acceptance on all 600 configurations
TODAY = {"mean": 0.749, "p90": 1.66}  # m, the smoothed sweep peak before this suite (same study)

_MODELS: dict = {}


def _models(study: StudyConfig, term: SourceTermConfig) -> dict:
    """One forward model per inlet (cached on disk; built once per process)."""
    key = (study.key(), repr(term.forward_key()))
    if key not in _MODELS:
        from smelldiff.dispersion.domain import DispersionDomain
        from smelldiff.dispersion.filaments import FilamentConfig
        from smelldiff.world.room import load_room

        room = load_room(study.world)
        filament = FilamentConfig(dt=study.dt, obstacle_mode=study.obstacle_mode)
        _MODELS[key] = {v: source_receptor_model(DispersionDomain.build(room, flow_backend(study.flow, v).solve(room)),
                                                 study.gas, filament, term) for v in study.inlets}
    return _MODELS[key]


def _residual_sd(y: np.ndarray, g_true: np.ndarray, term: SourceTermConfig) -> float:
    """sd of the log residual at the true source, rate and height fitted; ``g_true`` (H, N)."""
    f = term.floor * float(y.max())
    fits = [_log_likelihood(y, g[None], term) for g in g_true]  # (log-likelihood, rate) per height
    best = int(np.argmax([ll[0] for ll, _ in fits]))
    q = fits[best][1][0]
    return float(np.sqrt(np.mean((np.log(y + f) - np.log(q * g_true[best] + f)) ** 2)))


def _case(job: tuple) -> dict:
    """Every floor x temperature for one configuration: mode and mean errors, coverage, residual sds."""
    study, term, floors, temperatures, record, sweep_mean, observed, field = job
    model = _models(study, term)[record["inlet"]]
    truth = np.asarray(record["source"][:2])
    sweep = SweepMap(study.gas, model.grid, sweep_mean.astype(float), observed.astype(np.int64))
    out = {"id": record["id"], "inlet": record["inlet"], "position_hash": record["position_hash"],
           "peak_m": float(np.linalg.norm(np.asarray(record["peaks"]["sweep_smoothed"]) - truth)), "floors": {}}
    g_true, _ = model.responses(truth[None], sweep.observed)
    y = np.maximum(sweep.mean[sweep.observed], 0.0)
    y_field = np.maximum(field[sweep.observed].astype(float), 0.0)
    half_cell = 0.5 * model.grid.resolution * np.sqrt(2.0) + 1e-9
    for floor in floors:
        t = replace(term, floor=floor, sigma=1.0, temperature=1.0)
        evidence = log_likelihood_map(sweep, model, t)
        rows = {}
        for temp in temperatures:
            post = posterior(study.gas, *evidence, replace(t, temperature=temp))
            rows[temp] = {"mode_m": float(np.linalg.norm(post.mode - truth)),
                          "mean_m": float(np.linalg.norm(post.mean - truth)),
                          "covered": bool(np.min(np.linalg.norm(post.region - truth, axis=1)) <= half_cell),
                          "radius_m": post.radius}
        out["floors"][floor] = {"by_temperature": rows, "sigma_sweep": _residual_sd(y, g_true[:, 0], t),
                                "sigma_field": _residual_sd(y_field, g_true[:, 0], t) if y_field.max() > 0 else None}
    return out


def _stats(errors) -> dict:
    e = np.asarray(errors, dtype=float)
    return {"n": len(e), "mean_m": float(e.mean()), "median_m": float(np.median(e)),
            "p90_m": float(np.percentile(e, 90)), "beyond_0.5m": float(np.mean(e > 0.5))}


@dataclass
class SourceInferenceSuite:
    study: StudyConfig  # conf/study/, composed by the suite config
    source_term: dict  # SourceTermConfig fields that differ from its defaults (the deployed settings)
    floors: list  # detection floors tried on the training split (fractions of the largest reading)
    temperatures: list  # tempering grid T (divisors of the sigma = 1 log-likelihood)
    study_dir: str
    workers: int
    progress: bool

    def run(self, out_dir) -> dict:
        from tqdm import tqdm

        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        study = replace(self.study, maps=True)
        folder = study_folder(self.study_dir, study)
        records = generate_study(study, folder, self.workers, self.progress)
        maps = load_maps(folder, [r["id"] for r in records], study)
        term = SourceTermConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in self.source_term.items()})
        _models(study, term)  # build (and cache) the forward models before any worker starts
        floors, temps = [float(f) for f in self.floors], [float(t) for t in self.temperatures]
        jobs = [(study, term, floors, temps, r, maps["sweep"][i], maps["observed"][i], maps["field"][i])
                for i, r in enumerate(records)]
        bar = tqdm(total=len(jobs), desc="source inference", disable=not self.progress)
        cases = []
        with ProcessPoolExecutor(max(1, self.workers)) as pool:
            for case in pool.map(_case, jobs, chunksize=4):
                cases.append(case)
                bar.update()
        bar.close()
        train = np.array([c["position_hash"] % 100 < TRAIN_PERCENT for c in cases])
        tr = [c for c, t in zip(cases, train, strict=True) if t]
        # 1. the floor: training mean error of the mode at the untempered likelihood
        untempered = temps[int(np.argmin(np.abs(np.asarray(temps) - 1.0)))]
        score = {f: np.mean([c["floors"][f]["by_temperature"][untempered]["mode_m"] for c in tr]) for f in floors}
        floor = min(floors, key=lambda f: (score[f], f))
        # 2. sigma at that floor, against the sweep and against the time-averaged field
        sigma = float(np.median([c["floors"][floor]["sigma_sweep"] for c in tr]))
        field_sds = [c["floors"][floor]["sigma_field"] for c in tr if c["floors"][floor]["sigma_field"] is not None]
        sigma_field = float(np.median(field_sds))
        # 3. the tempering T of the sigma = 1 likelihood: the smallest whose credible region covers enough
        coverage = {t: np.mean([c["floors"][floor]["by_temperature"][t]["covered"] for c in tr]) for t in temps}
        ok = [t for t in sorted(temps) if coverage[t] >= term.credible]
        temp = ok[0] if ok else max(temps)
        chosen = {"floor": floor, "sigma": sigma, "tempering_T": temp,
                  "temperature": temp / sigma**2 if sigma > 0 else None, "sigma_field": sigma_field,
                  "train_coverage": float(coverage[temp])}
        per_case = []
        for c, t in zip(cases, train, strict=True):
            r = c["floors"][floor]["by_temperature"][temp]
            per_case.append({"id": c["id"], "inlet": c["inlet"], "split": "train" if t else "eval",
                             "peak_m": c["peak_m"], "mode_m": r["mode_m"], "mean_m": r["mean_m"],
                             "covered": r["covered"], "credible_radius_m": r["radius_m"],
                             "sigma_sweep": c["floors"][floor]["sigma_sweep"]})
        write_csv(out_dir / "per_case.csv", per_case)
        rows = []
        for split, keep in (("all", lambda p: True), ("train", lambda p: p["split"] == "train"),
                            ("eval", lambda p: p["split"] == "eval"),
                            *[(f"all, {v} m/s", lambda p, v=v: p["inlet"] == v) for v in study.inlets]):
            sel = [p for p in per_case if keep(p)]
            for method, key in (("smoothed sweep peak", "peak_m"), ("posterior mode (ours)", "mode_m"),
                                ("posterior mean", "mean_m")):
                rows.append({"split": split, "method": method, **_stats([p[key] for p in sel]),
                             "coverage": float(np.mean([p["covered"] for p in sel])) if key != "peak_m" else None})
        columns = ["split", "method", "n", "mean_m", "median_m", "p90_m", "beyond_0.5m", "coverage"]
        write_table(out_dir, rows, columns, f"Source error (m) from one sweep, {study.world}, {study.gas}, "
                    f"{len(cases)} configurations; forward model from each inlet's flow, no library",
                    "tab:source_inference")
        calib = [{"floor": f, "tempering_T": t, "train_mode_mean_m": float(np.mean(
                     [c["floors"][f]["by_temperature"][t]["mode_m"] for c in tr])),
                  "train_coverage": float(np.mean([c["floors"][f]["by_temperature"][t]["covered"] for c in tr]))}
                 for f in floors for t in temps]
        write_csv(out_dir / "calibration.csv", calib)
        (out_dir / "chosen.md").write_text("Settings chosen on the training split\n\n" + markdown_table(
            [chosen | {"term": str(asdict(term))}], list(chosen) + ["term"], 4))
        allrow = {r["method"]: r for r in rows if r["split"] == "all"}
        ours = allrow["posterior mode (ours)"]
        (out_dir / "paper_vs_ours.md").write_text(
            "# Source inference without a library (ours; the paper has no such table)\n\n"
            + markdown_table([
                {"quantity": "mean error, all configurations (m)", "target": TARGET["mean"],
                 "smoothed peak": allrow["smoothed sweep peak"]["mean_m"], "ours": ours["mean_m"]},
                {"quantity": "P90 error, all configurations (m)", "target": TARGET["p90"],
                 "smoothed peak": allrow["smoothed sweep peak"]["p90_m"], "ours": ours["p90_m"]},
                {"quantity": f"credible region coverage (nominal {term.credible})", "target": term.credible,
                 "smoothed peak": None, "ours": ours["coverage"]}],
                ["quantity", "target", "smoothed peak", "ours"])
            + f"\nMeasured forward-model error (log residual sd at the true source, training split): "
              f"{sigma:.3f} against the sweep, {sigma_field:.3f} against the time-averaged filament field.\n")
        plot_error_cdfs(out_dir / "error_cdf.png", {label: [p[key] for p in per_case] for key, label in (
            ("peak_m", "smoothed sweep peak"), ("mode_m", "posterior mode (ours)"), ("mean_m", "posterior mean"))},
            "source error (m)", "share of configurations", 2.5)
        return {"mean_m": ours["mean_m"], "p90_m": ours["p90_m"], **chosen}
