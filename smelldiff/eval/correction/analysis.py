"""The paper's analysis of the geometry study (Section "Obstacle-Aware Source Estimation").

Deduplication, the position-hash split, displacement (peak-to-source > 0.5 m), the
source-referenced fit d = l - c, the peak-local gate G(p) = [l_p <= l_max and |u_p| >= u_min]
with thresholds chosen by training F1 on the paper's grid, forward matching J(p, v) (the training
simulation at the same inlet whose peak is nearest; equidistant sources within 1e-12 m averaged),
the ported gate (source-local thresholds applied to peak-local variables without refitting), and
a learned gate over more peak-local features. Everything is chosen on the training split.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smelldiff.correction.gate import f1, forward_match, gate_decision, ray_distance
from smelldiff.eval.correction.map_matching import MapLibrary, choose_smoothed_matching, estimate_sources, fit_map_gate
from smelldiff.world.raycast import PAPER_MAX_RANGE

DISPLACED_M = 0.5
CHANGE_M = 0.05
ALTERNATIVE = {"sweep_smoothed": "sweep_raw", "sweep_raw": "sweep_smoothed", "field_smoothed": "field_raw",
               "field_raw": "field_smoothed"}
TRAIN_PERCENT = 52  # position hashes below this percentile go to training (paper: 220 / 204)


@dataclass
class StudyArrays:
    """One row per unique configuration; positions (N, 2) m, flows (N, 2) m/s."""

    ids: list[str]
    inlet: np.ndarray
    source: np.ndarray
    peak: np.ndarray
    alt_peak: np.ndarray  # the other peak definition of the same map (raw <-> smoothed)
    flow_peak: np.ndarray
    flow_source: np.ndarray
    train: np.ndarray
    boxes: np.ndarray  # (M, 2, 2) planar CAD obstacles
    size: np.ndarray  # (2,) room extent, m
    n_duplicates: int

    @property
    def error(self) -> np.ndarray:
        return np.linalg.norm(self.peak - self.source, axis=1)

    @property
    def displaced(self) -> np.ndarray:
        return self.error > DISPLACED_M


def study_arrays(records: list[dict], observed: str, boxes: np.ndarray, size) -> StudyArrays:
    """Exact duplicates (same inlet, source and peaks) removed, then the position-hash split."""
    seen, unique = set(), []
    for r in sorted(records, key=lambda r: r["id"]):
        key = (r["inlet"], tuple(r["source"]), tuple(tuple(p) for p in r["peaks"].values()))
        if key not in seen:
            seen.add(key)
            unique.append(r)
    if not unique:
        raise ValueError("the study holds no records")
    if observed not in unique[0]["peaks"]:
        raise ValueError(f"observed peak must be one of {sorted(unique[0]['peaks'])}, got {observed!r}")
    hashes = np.array([r["position_hash"] for r in unique], dtype=np.int64)
    return StudyArrays([r["id"] for r in unique], np.array([r["inlet"] for r in unique]),
                       np.array([r["source"][:2] for r in unique]), np.array([r["peaks"][observed] for r in unique]),
                       np.array([r["peaks"][ALTERNATIVE[observed]] for r in unique]),
                       np.array([r["flow"][observed] for r in unique]), np.array([r["flow"]["source"] for r in unique]),
                       (hashes % 100) < TRAIN_PERCENT, np.asarray(boxes, dtype=float), np.asarray(size, dtype=float),
                       len(records) - len(unique))


def source_referenced_fit(s: StudyArrays) -> dict:
    """d = l - c on the displaced training cases whose source ray meets the obstacle (l finite);
    held-out MAE and R^2 on the eligible displaced evaluation cases, beside the training-mean baseline."""
    ell = ray_distance(s.source, s.flow_source, s.boxes)
    d = s.error
    fit = s.train & s.displaced & np.isfinite(ell)
    held = ~s.train & s.displaced & np.isfinite(ell)
    out = {"n_fit": int(fit.sum()), "n_eval": int(held.sum()),
           "n_displaced_without_hit": int((s.displaced & ~np.isfinite(ell)).sum())}
    if fit.sum() == 0:
        return out | {"c": None, "mae": None, "r2": None, "baseline_mae": None}
    c = float(np.mean(ell[fit] - d[fit]))
    if held.sum() == 0:
        return out | {"c": c, "mae": None, "r2": None, "baseline_mae": None}
    pred = ell[held] - c
    resid = d[held] - pred
    ss = float(np.sum((d[held] - d[held].mean()) ** 2))
    return out | {"c": c, "mae": float(np.mean(np.abs(resid))), "r2": 1 - float(np.sum(resid**2)) / ss if ss > 0
                  else None, "baseline_mae": float(np.mean(np.abs(d[held] - d[fit].mean())))}


def fit_threshold_gate(ell: np.ndarray, speed: np.ndarray, truth: np.ndarray) -> dict:
    """(l_max, u_min) maximising F1 on the paper's grid (0.25 m and 0.05 m/s steps); ties: the
    first in grid order (smallest l_max, then smallest u_min)."""
    l_grid = np.arange(0.25, PAPER_MAX_RANGE + 1e-9, 0.25)
    u_grid = np.arange(0.0, float(np.max(speed, initial=0.0)) + 0.05 + 1e-9, 0.05)
    best = (-1.0, None, None)
    for lm in l_grid:
        for um in u_grid:
            score = f1((ell <= lm) & (speed >= um), truth)
            if score > best[0] + 1e-12:
                best = (score, float(lm), round(float(um), 4))
    return {"l_max": best[1], "u_min": best[2], "train_f1": best[0]}


def displacement_transfer(peaks: np.ndarray, inlets: np.ndarray, lib_peaks: np.ndarray, lib_sources: np.ndarray,
                          lib_inlets: np.ndarray, k: int, exclude: np.ndarray | None = None) -> np.ndarray:
    """Ours: move each peak back by the mean displacement (peak - source) of the k library cases at
    the same inlet whose peaks are nearest, so the estimate is not snapped to a library source.
    ``exclude``: (N, L) library cases a query may not use (its own position, for leave-one-out)."""
    est = peaks.astype(float).copy()
    shift = lib_peaks - lib_sources
    for i, (p, v) in enumerate(zip(peaks, inlets, strict=True)):
        ok = lib_inlets == v
        if exclude is not None:
            ok &= ~exclude[i]
        idx = np.flatnonzero(ok)
        if not len(idx):
            continue
        dist = np.linalg.norm(lib_peaks[idx] - p, axis=1)
        near = idx[np.lexsort((idx, dist))[:k]]  # nearest first, ties by library order
        est[i] = p - shift[near].mean(axis=0)
    return est


def choose_transfer_k(s: StudyArrays, ks=(1, 2, 3, 5, 8)) -> dict:
    """k of :func:`displacement_transfer` with the lowest leave-one-position-out error on the
    displaced training cases (each case may not use library cases at its own position)."""
    tr = np.flatnonzero(s.train)
    disp = tr[s.displaced[tr]]
    if not len(disp):
        return {"k": ks[0], "loo_error": None}
    same = np.all(s.source[disp][:, None, :] == s.source[tr][None, :, :], axis=2)
    errors = {}
    for k in ks:
        est = displacement_transfer(s.peak[disp], s.inlet[disp], s.peak[tr], s.source[tr], s.inlet[tr], k, same)
        errors[k] = float(np.linalg.norm(est - s.source[disp], axis=1).mean())
    best = min(ks, key=lambda k: (errors[k], k))
    return {"k": best, "loo_error": errors[best], "loo_errors": errors}


def peak_features(s: StudyArrays) -> np.ndarray:
    """(N, F) peak-local inputs of the learned gate (no source information): ray distance along
    the flow (capped at 8 m), flow speed, distance to the nearest obstacle face, distance to the
    nearest wall, the flow's component towards the nearest obstacle, the inlet setting, and the
    distance between the map's raw and smoothed peaks (a map that disagrees with itself)."""
    ell = np.minimum(ray_distance(s.peak, s.flow_peak, s.boxes), PAPER_MAX_RANGE)
    speed = np.linalg.norm(s.flow_peak, axis=1)
    lo, hi = s.boxes[:, 0][None], s.boxes[:, 1][None]  # (1, M, 2)
    nearest = np.clip(s.peak[:, None, :], lo, hi)  # closest point of each box
    gap = np.linalg.norm(s.peak[:, None, :] - nearest, axis=2)  # (N, M)
    k = np.argmin(gap, axis=1)
    to_box = nearest[np.arange(len(s.peak)), k] - s.peak
    towards = np.sum(s.flow_peak * to_box, axis=1) / np.maximum(np.linalg.norm(to_box, axis=1), 1e-9)
    wall = np.minimum(s.peak, s.size[None] - s.peak).min(axis=1)
    spread = np.linalg.norm(s.peak - s.alt_peak, axis=1)
    return np.column_stack([ell, speed, gap.min(axis=1), wall, towards, s.inlet, spread])


def fit_learned_gate(features: np.ndarray, truth: np.ndarray, seed: int = 0) -> dict:
    """Logistic regression on standardised peak-local features; the probability threshold is the
    training-F1 maximiser over cross-validated probabilities (5 folds), so it is not tuned on the
    cases it was fitted to."""
    from sklearn.linear_model import LogisticRegression
    from sklearn.model_selection import StratifiedKFold, cross_val_predict
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import PolynomialFeatures, StandardScaler

    def model():
        return make_pipeline(StandardScaler(), PolynomialFeatures(2), StandardScaler(),
                             LogisticRegression(C=1.0, max_iter=5000, class_weight="balanced"))

    folds = min(5, int(truth.sum()), int((~truth).sum()))
    if folds < 2:
        raise ValueError(f"the learned gate needs at least 2 displaced and 2 other training cases, got "
                         f"{int(truth.sum())} and {int((~truth).sum())}")
    cv = StratifiedKFold(folds, shuffle=True, random_state=seed)
    prob = cross_val_predict(model(), features, truth, cv=cv, method="predict_proba")[:, 1]
    grid = np.unique(np.round(prob, 4))
    scores = [f1(prob >= t, truth) for t in grid]
    threshold = float(grid[int(np.argmax(scores))])
    return {"model": model().fit(features, truth), "threshold": threshold, "train_f1": float(max(scores))}


def method_rows(s: StudyArrays, maps: np.ndarray | None = None, library=None,
                observed: np.ndarray | None = None, templates: np.ndarray | None = None) -> tuple[list[dict], dict]:
    """Table "Held-out source error after peak retrieval" on the evaluation split, and the details.

    ``maps`` (N, ny, nx), one observed map per row of ``s`` (``observed`` (N, ny, nx) bool: its cells
    that hold a reading; None: all), adds the whole-map matching rows
    (:mod:`smelldiff.eval.correction.map_matching`); their library is the training split's maps plus
    ``library`` (a :class:`~smelldiff.eval.correction.map_matching.MapLibrary` of extra positions), and
    ``templates`` (N, ny, nx) are the rows' time-averaged planes, the shift-refined estimate's
    templates (None: the maps). The maps' cell size is the room's over their shape."""
    ev, tr = ~s.train, s.train
    ell_p = ray_distance(s.peak, s.flow_peak, s.boxes)
    u_p = np.linalg.norm(s.flow_peak, axis=1)
    ell_s = ray_distance(s.source, s.flow_source, s.boxes)
    u_s = np.linalg.norm(s.flow_source, axis=1)
    calibrated = fit_threshold_gate(ell_p[tr], u_p[tr], s.displaced[tr])
    ported = fit_threshold_gate(ell_s[tr], u_s[tr], s.displaced[tr])
    feats = peak_features(s)
    learned = fit_learned_gate(feats[tr], s.displaced[tr])
    matched, ties = forward_match(s.peak[ev], s.inlet[ev], s.peak[tr], s.source[tr], s.inlet[tr])
    transfer_k = choose_transfer_k(s)
    moved = displacement_transfer(s.peak[ev], s.inlet[ev], s.peak[tr], s.source[tr], s.inlet[tr], transfer_k["k"])
    n = int(ev.sum())
    learned_call = learned["model"].predict_proba(feats[ev])[:, 1] >= learned["threshold"]
    oracle = s.displaced[ev]
    methods = {"peak alone": (np.zeros(n, dtype=bool), matched),
               "matching everywhere": (np.ones(n, dtype=bool), matched),
               "ported gate": (gate_decision(ell_p[ev], u_p[ev], ported), matched),
               "calibrated gate": (gate_decision(ell_p[ev], u_p[ev], calibrated), matched),
               "learned gate (ours)": (learned_call, matched), "oracle gate (true displacement)": (oracle, matched),
               "learned gate + displacement transfer (ours)": (learned_call, moved),
               "oracle gate + displacement transfer": (oracle, moved)}
    details = {"calibrated": calibrated, "ported": ported, "transfer": transfer_k,
               "learned": {k: v for k, v in learned.items() if k != "model"}, "tied_queries": int(np.sum(ties > 1))}
    if maps is not None:
        methods |= _map_methods(s, maps, observed, library, details, feats, learned_call,
                                maps if templates is None else templates)
    base = np.linalg.norm(s.peak[ev] - s.source[ev], axis=1)
    disp = s.displaced[ev]
    rows, errors = [], {}
    for name, (call, candidate) in methods.items():
        est = np.where(call[:, None], candidate, s.peak[ev])
        err = np.linalg.norm(est - s.source[ev], axis=1)
        errors[name] = err
        tp = int(np.sum(call & disp))
        rows.append({"method": name, "all mean": float(err.mean()), "P95": float(np.percentile(err, 95)),
                     "displaced": float(err[disp].mean()) if disp.any() else None,
                     "non-displaced": float(err[~disp].mean()) if (~disp).any() else None,
                     "calls": f"{int(call.sum())}/{len(call)}",
                     "precision": tp / call.sum() if call.sum() else None,
                     "recall": tp / disp.sum() if disp.sum() else None,
                     "improved": int(np.sum(err < base - CHANGE_M)), "degraded": int(np.sum(err > base + CHANGE_M)),
                     "non-displaced degraded": int(np.sum((err > base + CHANGE_M) & ~disp))})
    details["errors"] = errors
    return rows, details


def _map_methods(s: StudyArrays, maps: np.ndarray, observed: np.ndarray | None, extra, details: dict,
                 feats: np.ndarray, learned_call: np.ndarray, templates: np.ndarray) -> dict:
    ev, tr = ~s.train, s.train
    seen = np.ones(maps.shape, dtype=bool) if observed is None else observed
    cells = np.asarray(s.size, dtype=float) / np.array(maps.shape[:0:-1])  # (x, y) m per cell
    if not np.isclose(cells[0], cells[1]):
        raise ValueError(f"maps of {maps.shape[1:]} cells over a {s.size} m room have non-square cells")
    library = MapLibrary(maps[tr], s.source[tr], s.peak[tr], s.inlet[tr], seen[tr], templates[tr])
    if extra is not None:
        library = library + extra
    own = np.all(s.source[tr][:, None, :] == library.sources[None, :, :], axis=2)  # leave one position out
    choice, loo, chosen_library = choose_smoothed_matching(maps[tr], seen[tr], s.inlet[tr], s.source[tr],
                                                           s.peak[tr], library, own, float(cells[0]))
    gate = fit_map_gate(loo, s.peak[tr], s.displaced[tr])
    est = estimate_sources(choice, maps[ev], seen[ev], s.inlet[ev], chosen_library, s.peak[ev])
    loo = np.where(np.isnan(loo), s.peak[tr], loo)
    est = np.where(np.isnan(est), s.peak[ev], est)
    shift_tr, shift_ev = np.linalg.norm(loo - s.peak[tr], axis=1), np.linalg.norm(est - s.peak[ev], axis=1)
    call = shift_ev > gate["tau"]
    # the learned gate again, with the map evidence (how far matching moves the peak) as one more input;
    # the training inputs are leave-one-position-out, as the evaluation ones are out of sample
    evidence = fit_learned_gate(np.column_stack([feats[tr], shift_tr]), s.displaced[tr])
    evidence_call = (evidence["model"].predict_proba(np.column_stack([feats[ev], shift_ev]))[:, 1]
                     >= evidence["threshold"])
    details["map_matching"] = choice | {"library_maps": len(library.maps), "extra_maps": 0 if extra is None
                                        else len(extra.maps)}
    details["map_gate"] = gate
    details["learned_gate_with_map_evidence"] = {k: v for k, v in evidence.items() if k != "model"}
    return {"map matching everywhere (dense library)": (np.ones(int(ev.sum()), dtype=bool), est),
            "map gate + map matching (ours)": (call, est),
            "learned gate + map matching (ours)": (learned_call, est),
            "learned gate with map evidence + map matching (ours)": (evidence_call, est),
            "oracle gate + map matching": (s.displaced[ev], est)}


def displaced_counts(s: StudyArrays) -> list[dict]:
    """Displaced configurations per inlet setting (all unique configurations)."""
    return [{"inlet (m/s)": float(v), "displaced": int(np.sum(s.displaced & (s.inlet == v))),
             "configurations": int(np.sum(s.inlet == v))} for v in np.unique(s.inlet)]
