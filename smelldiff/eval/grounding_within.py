"""Grounding within a graph's gases (:meth:`smelldiff.graph.grounding.Grounder.within`): its
threshold calibrated on the development split and its decisions on both splits.

Every unnamed request meets every room of one to three of the eight catalogue gases (92 rooms). A
gas request in a room that holds its gas should get that gas ("right"; another held gas is
"wrong"); in a room that lacks it, and for air and outside requests in any room, no goal ("absent
gas accepted", "air and outside accepted"). Each rate is a mean over requests of the mean over
their rooms, so every request weighs the same. The graph decision is the catalogue-wide answer
where that is a held gas, else the within-graph one; the catalogue-only rule is the baseline.

Calibration: the ``held_threshold`` with the most right answers among those whose false accepts
(absent-gas and air / outside requests pooled) stay within ``max_false_rate``; the
development split is scored by cross-validation over contiguous folds (the request file lists a
gas's paraphrases together, so interleaved folds would train on each held-out request's near
twins and flatten the trade-off the threshold is chosen on).
"""

from __future__ import annotations

import itertools

import numpy as np

from smelldiff.graph.grounding import AIR, Grounder, Grounding
from smelldiff.graph.request_set import NONE, Request

ROOM_SIZES = (1, 2, 3)


def rooms(gases: list[str]) -> list[frozenset[str]]:
    """Every set of one to three of ``gases``."""
    return [frozenset(c) for k in ROOM_SIZES for c in itertools.combinations(gases, k)]


def fold_scores(grounder: Grounder, dev: list[Request], folds: int, contiguous: bool) -> np.ndarray:
    """The development split's decision scores, out of sample: each of ``folds`` folds is scored by
    a classifier fitted without it; folds are runs of consecutive requests (``contiguous``) or
    every folds-th request. A decision without a classifier (``margin``) is scored as it is."""
    queries = [r.query for r in dev]
    if grounder.config.decision == "margin":
        return grounder.decision_scores(queries)
    parts = np.array_split(np.arange(len(dev)), folds) if contiguous else [np.arange(k, len(dev), folds)
                                                                            for k in range(folds)]
    out = None
    for idx in parts:
        held = [queries[i] for i in idx]
        scores = Grounder(grounder.encoder, grounder.config, holdout=held).decision_scores(held)
        out = np.zeros((len(dev), scores.shape[1])) if out is None else out
        out[idx] = scores
    return out


class RoomDecisions:
    """Every unnamed request against every room: what the catalogue-wide answer gives there, and
    the within-graph candidate (:meth:`Grounder.within` at threshold 0) with its probability, so
    that any ``held_threshold`` is one comparison."""

    def __init__(self, grounder: Grounder, pairs: list[tuple[Request, Grounding]], gases: list[str]):
        at_zero = grounder.with_settings(held_threshold=0.0)
        self.rows = []  # (request index, is a gas request, room holds its gas, expected, catalogue, candidate, p)
        unnamed = [(r, a) for r, a in pairs if not a.named]
        for i, (request, answer) in enumerate(unnamed):
            for room in rooms(gases):
                catalogue = answer.gas if answer.accepted and answer.gas in room else None
                inside = None if catalogue is not None else at_zero.within(answer, room)
                candidate = inside.gas if inside is not None and inside.accepted else None
                p = inside.probability if candidate is not None else -1.0
                self.rows.append((i, request.gas not in (AIR, NONE), request.gas in room, request.gas, catalogue,
                                  candidate, p))
        self.probabilities = sorted({r[6] for r in self.rows if r[5] is not None})

    def rates(self, held_threshold: float | None) -> dict:
        """Rates (module docstring) with ``held_threshold`` (None: the catalogue-only rule)."""
        per: dict = {}
        for i, for_gas, holds, expected, catalogue, candidate, p in self.rows:
            gas = catalogue if catalogue is not None else (
                candidate if held_threshold is not None and candidate is not None and p >= held_threshold else None)
            kind = ("right" if gas == expected else "wrong" if gas is not None else "none") if for_gas and holds \
                else ("false" if gas is not None else "none")
            per.setdefault((i, for_gas and holds, for_gas), []).append(kind)

        def mean(keys, kind):
            return float(np.mean([np.mean([k == kind for k in per[key]]) for key in keys])) if keys else float("nan")
        present = [k for k in per if k[1]]
        absent = [k for k in per if not k[1] and k[2]]
        other = [k for k in per if not k[2]]
        return {"right": mean(present, "right"), "wrong": mean(present, "wrong"),
                "absent gas accepted": mean(absent, "false"), "air and outside accepted": mean(other, "false"),
                "false accepts": mean(absent + other, "false"), "gas requests": len(present),
                "other requests": len(other)}

    def calibrate(self, max_false_rate: float) -> float:
        """``held_threshold``: the most right answers with the false accepts within
        ``max_false_rate``; ties: fewer false accepts, then the lower threshold."""
        values = self.probabilities
        candidates = [0.0] + [(a + b) / 2 for a, b in itertools.pairwise(values)] + [1.0]
        best = None
        for tau in candidates:
            r = self.rates(tau)
            if r["false accepts"] > max_false_rate + 1e-12:
                continue
            key = (-round(r["right"], 12), round(r["false accepts"], 12), tau)
            best = key if best is None or key < best else best
        if best is None:
            raise ValueError(f"no held_threshold keeps the development split's false accepts within {max_false_rate}")
        return round(best[2], 4)

