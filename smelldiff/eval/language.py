"""Suite ``language``: grounding evaluations (paper Table "Language evaluation", and beyond).

1. The paper's table on its protocol (conf/language/queries.yaml): the integrated query test
   against a swept scene graph, and the small development / held-out probes scored by the dense
   encoder alone with bare names, enriched descriptions and enriched + NNN.
2. Our table on the protocol-written requests (conf/language/requests.yaml; development and test
   splits): every available encoder x representation x hubness correction x lexical weight with
   the margin-over-air decision, the open-set decision (smelldiff.graph.open_set) as a verifier
   of the scores' winner and as the classifier that also ranks, over its regularisation grid, the
   lexical-only (BM25) baseline and chance. Top-1 and top-2 over the 8 gases, air requests, and,
   with an acceptance threshold calibrated on the development split (at most
   ``max_false_accept_rate`` of its air and outside requests accepted), the accepted-correct gas
   requests and the false accepts on air and outside requests. The open-set rows' development
   numbers are cross-validated; rejection_curve.csv / .png trace each decision's trade-off.
3. The selection: the configuration with the most correct development decisions (a gas request
   accepted as its gas, an air or outside request given no goal; ties: top-1, top-2, the
   classifier's out-of-sample log loss, then the earlier encoder and the simpler grid entry) and its
   calibrated threshold, compared with conf/grounding/default.yaml; latency per request and model
   size per encoder.
   The selected grounding within rooms of one to three gases (in_graph.md,
   :mod:`smelldiff.eval.grounding_within`) gives its calibrated ``held_threshold``.
4. Absent gases against the graph (which holds three of the eight): requests for the other five
   must never get a goal.
5. Requests that say where (conf/language/relations.yaml): six multi-leak scenes, each graph built
   from its zones (the language part alone: the zones sit at their stated sources), the zone
   picked by our relational grounding against the where-blind baseline (the strongest zone of
   the grounded gas), per split; impossible requests must get no goal.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.dispersion.gases import gas_catalogue
from smelldiff.eval.grounding_within import RoomDecisions, fold_scores
from smelldiff.eval.tables import markdown_table, write_csv, write_table
from smelldiff.graph.encoders import EncoderError, build_encoder
from smelldiff.graph.grounding import AIR, Grounder, GroundingConfig, grounding_config, language_config
from smelldiff.graph.olfactory_graph import OlfactoryGraph
from smelldiff.graph.request_set import NONE, Request, relational_set, requests
from smelldiff.mapping.estimators import SourceEstimate
from smelldiff.mapping.zones import Zone
from smelldiff.mission.peak_graph import peak_scene_graph
from smelldiff.world.room import load_room

PAPER = [("integrated query test", "pipeline descriptions", "7/9"), ("probe development", "enriched descriptions",
         "8/9"), ("probe held-out", "bare names", "3/10"), ("probe held-out", "enriched descriptions", "3/10"),
         ("probe held-out", "enriched + NNN", "5/10")]
PAPER_SETTINGS = {"bare names": ("bare", "none"), "enriched descriptions": ("enriched", "none"),
                  "enriched + NNN": ("enriched", "nnn")}
REPRESENTATIONS = [("bare", "max"), ("enriched", "max"), ("ensemble", "max"), ("ensemble", "mean")]


def outcome(request: Request, answer) -> dict:
    """Correctness of one catalogue-level answer: top-1 / top-2 of the ranking (gas and air
    requests), and the decision (a gas request accepted as its gas, an air or outside request not
    accepted as any gas)."""
    top = answer.top(2)
    decided = answer.gas == request.gas and answer.accepted if request.gas not in (AIR, NONE) else not answer.accepted
    return {"top1": top[0] == request.gas, "top2": request.gas in top, "decision": bool(decided),
            "false_accept": bool(answer.accepted and answer.gas != request.gas)}


def scene_graph(scene: dict, encoder) -> OlfactoryGraph:
    """The olfactory graph of a relational scene: one zone per listed source (its estimate the
    stated position, its peak the stated one)."""
    room = load_room(scene["world"])
    zones, estimates = {}, {}
    for item in scene["zones"]:
        gas, pos = item["gas"], np.asarray(item["position"], dtype=float)
        k = len(zones.setdefault(gas, []))
        cell = room.grid2d.cell_of(pos)[None]
        zones[gas].append(Zone(gas, k, cell, room.resolution**2, float(item["peak"]), pos, float(item["peak"]), 1.0))
        estimates.setdefault(gas, []).append(SourceEstimate(gas, "stated", pos, k))
    return OlfactoryGraph.build(room, zones, estimates, encoder, {"scene": True})


def acceptance_values(answers) -> np.ndarray:
    """(N,) the value each unnamed answer's acceptance is thresholded on: the margin over air
    (decision ``margin``) or the winner's probability (``classifier``, ``verifier``); -inf where the
    winner is air or outside, which no threshold accepts."""
    out = []
    for a in answers:
        if a.outside is not None:
            out.append(-np.inf if a.ranking[0][0] == AIR or a.outside > a.probability else a.probability)
        else:
            out.append(-np.inf if a.ranking[0][0] == AIR else a.margin)
    return np.array(out, dtype=np.float64)


def calibrate_threshold(values: np.ndarray, wants_accept: np.ndarray, right_gas: np.ndarray,
                        max_false_rate: float) -> float:
    """The acceptance threshold that maximises correct decisions on unnamed requests while
    accepting at most ``max_false_rate`` of the air and outside ones.

    values: (N,) from :func:`acceptance_values`; wants_accept: (N,) the request is for a gas;
    right_gas: (N,) the ranked winner is the expected gas. Ties: fewest accepts of anything but
    the right gas, then the lowest threshold. Candidates lie midway between sorted finite values."""
    m = np.sort(np.unique(values[np.isfinite(values)]))
    candidates = np.concatenate([[m[0] - 1.0], (m[:-1] + m[1:]) / 2, [m[-1] + 1.0]]) if len(m) else np.array([0.0])
    allowed = max_false_rate * np.sum(~wants_accept)
    best = None
    for tau in candidates:
        accept = values >= tau
        if np.sum(accept & ~wants_accept) > allowed + 1e-9:
            continue
        correct = np.sum(accept & wants_accept & right_gas) + np.sum(~accept & ~wants_accept)
        false = np.sum(accept & ~(wants_accept & right_gas))
        key = (-int(correct), int(false), float(tau))
        if best is None or key < best[0]:
            best = (key, float(tau))
    return round(best[1], 4)


def rejection_curve(values: np.ndarray, wants_accept: np.ndarray, right_gas: np.ndarray) -> list[dict]:
    """The trade-off of one decision rule over its threshold (unnamed requests): the share of gas
    requests accepted as their gas against the share of air and outside requests accepted."""
    finite = np.sort(np.unique(values[np.isfinite(values)]))
    rows = []
    for tau in np.concatenate([finite, [np.inf]]):
        accept = values >= tau
        rows.append({"threshold": float(tau),
                     "accepted correct": float(np.mean(accept[wants_accept] & right_gas[wants_accept])),
                     "air and outside accepted": float(np.mean(accept[~wants_accept]))})
    return rows


def rejection_figure(curves: dict[str, list[dict]], chosen: dict[str, tuple[float, float]], path: Path) -> None:
    """Accepted-correct share against the air / outside accept share per decision rule, with
    each rule's calibrated point."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.2, 4.0))
    for label, rows in curves.items():
        line, = ax.step([r["air and outside accepted"] for r in rows], [r["accepted correct"] for r in rows],
                        where="post", label=label)
        x, y = chosen[label]
        ax.plot([x], [y], "o", color=line.get_color())
    ax.set_xlabel("air and outside requests accepted as a gas (share)")
    ax.set_ylabel("gas requests accepted as their gas (share)")
    ax.set_title("Grounding rejection, development split (out of sample)", fontsize=9)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


@dataclass
class LanguageSuite:
    encoders: list[dict]
    grounding: GroundingConfig  # conf/grounding/default.yaml (the grid varies it)
    corrections: list[str]
    lexical_weights: list[float]
    classifier_cs: list[float]      # the open-set decision's inverse regularisations (grid rows)
    classifier_balanced: list[bool]  # and its class weighting: none, or balanced (grid rows)
    folds: int                      # cross-validation folds of the development split (classifier rows)
    max_false_accept_rate: float    # calibration: at most this share of air / outside requests accepted
    world: str
    speed: float
    sources: dict
    sweep: dict
    filament: FilamentConfig  # conf/dispersion/
    integrated: bool
    # Encoders above this size cannot be the default: the proxy of the 50 ms-per-request budget that
    # benchmarks/language.py measures (a timing would make the selection depend on the machine's load).
    max_parameters_m: float
    seed: int

    def _available(self):
        for enc_cfg in self.encoders:
            enc_cfg = dict(enc_cfg)
            if enc_cfg.get("name") == "clip" and not enc_cfg.get("pretrained"):
                yield enc_cfg["name"], None, "no local open_clip checkpoint configured"
                continue
            try:
                yield enc_cfg["name"], build_encoder(**enc_cfg), ""
            except EncoderError as e:
                yield enc_cfg["name"], None, str(e)

    def grid(self) -> list[dict]:
        base = asdict(self.grounding)
        out = []
        for rep, agg in REPRESENTATIONS:
            for corr in self.corrections:
                for w in self.lexical_weights:
                    out.append(base | {"representation": rep, "aggregate": agg, "correction": corr,
                                       "lexical_weight": float(w), "dense": True, "decision": "margin"})
        out.append(base | {"representation": "ensemble", "aggregate": "max", "correction": "none",
                           "lexical_weight": 1.0, "dense": False, "decision": "margin"})
        # simpler first: the verifier ranks by the unfitted scores, the classifier's ranking is fitted
        for decision in ("verifier", "classifier"):
            for w in self.lexical_weights:
                for c in self.classifier_cs:
                    for balanced in self.classifier_balanced:
                        out.append(base | {"representation": "ensemble", "aggregate": "max", "correction": "none",
                                           "lexical_weight": float(w), "dense": True, "decision": decision,
                                           "classifier_c": float(c), "classifier_balanced": bool(balanced)})
        return out

    def dev_scores(self, encoder, cfg: GroundingConfig, grounder: Grounder, dev: list[Request]) -> np.ndarray:
        """The development split's decision scores, out of sample: with the classifier, each of
        ``folds`` folds (every folds-th request) is scored by a classifier fitted without it."""
        return fold_scores(grounder, dev, self.folds, contiguous=False)

    def evaluate(self, encoder, cfg: GroundingConfig, dev: list[Request], test: list[Request]) -> dict:
        grounder = Grounder(encoder, cfg)
        scores = {"dev": self.dev_scores(encoder, cfg, grounder, dev),
                  "test": grounder.decision_scores([r.query for r in test])}
        dev_answers = grounder.ground_many([r.query for r in dev], scores["dev"])
        unnamed = [(r, a) for r, a in zip(dev, dev_answers, strict=True) if not a.named]
        values = acceptance_values([a for _, a in unnamed])
        wants = np.array([r.gas not in (AIR, NONE) for r, _ in unnamed])
        right = np.array([a.ranking[0][0] == r.gas for r, a in unnamed])
        tau = calibrate_threshold(values, wants, right, self.max_false_accept_rate)
        if cfg.decision != "margin":
            tau = min(max(tau, 0.0), 1.0)  # a probability: the end candidates accept everything or nothing
        calibrated = grounder.with_threshold(tau)
        row = {"accept_threshold": tau}
        for split, rs in (("dev", dev), ("test", test)):
            got = calibrated.ground_many([r.query for r in rs], scores[split])
            res = [outcome(r, a) for r, a in zip(rs, got, strict=True)]
            gas = [x for r, x in zip(rs, res, strict=True) if r.gas not in (AIR, NONE)]
            air = [x for r, x in zip(rs, res, strict=True) if r.gas == AIR]
            outside = [x for r, x in zip(rs, res, strict=True) if r.gas == NONE]
            row |= {f"{split} top-1": f"{sum(x['top1'] for x in gas)}/{len(gas)}",
                    f"{split} top-2": f"{sum(x['top2'] for x in gas)}/{len(gas)}",
                    f"{split} air": f"{sum(x['top1'] for x in air)}/{len(air)}",
                    f"{split} accepted correct": f"{sum(x['decision'] for x in gas)}/{len(gas)}",
                    f"{split} air false accepts": f"{sum(x['false_accept'] for x in air)}/{len(air)}",
                    f"{split} outside false accepts": f"{sum(x['false_accept'] for x in outside)}/{len(outside)}",
                    f"{split} decisions": f"{sum(x['decision'] for x in res)}/{len(res)}",
                    f"_{split}_key": (sum(x["decision"] for x in res), sum(x["top1"] for x in gas),
                                      sum(x["top2"] for x in gas)),
                    f"_{split}_answers": list(zip(rs, got, strict=True))}
        row["_curve"] = rejection_curve(values, wants, right)
        row["_dev_log_loss"] = -np.inf
        if cfg.decision != "margin":  # out-of-sample log loss over every development request
            classes = [*grounder.names, NONE]
            probs = scores["dev"][:, -len(classes):]
            p = probs[np.arange(len(dev)), [classes.index(r.gas) for r in dev]]
            row["_dev_log_loss"] = float(np.mean(-np.log(np.clip(p, 1e-12, 1.0))))
        return row

    def run(self, out_dir: str | Path) -> dict:
        out_dir = Path(out_dir)
        dev, test = requests("development"), requests("test")
        rows, skipped, latency, best, best_any, results = [], [], [], None, None, {}
        default_encoder = None
        for e_index, (name, encoder, why) in enumerate(self._available()):
            if encoder is None:
                skipped.append({"encoder": name, "reason": why})
                continue
            if name == grounding_config().encoder:
                default_encoder = encoder
            latency.append(self.latency(name, encoder, test))
            eligible = encoder.n_parameters() / 1e6 <= self.max_parameters_m
            for g_index, settings in enumerate(self.grid()):
                cfg = GroundingConfig(**(settings | {"encoder": name}))
                r = self.evaluate(encoder, cfg, dev, test)
                label = "BM25 only" if not cfg.dense else f"{cfg.representation}" + (
                    f" ({cfg.aggregate})" if cfg.representation == "ensemble" else "")
                weights = ", balanced" if cfg.classifier_balanced else ""
                decision = "margin" if cfg.decision == "margin" else f"{cfg.decision} (C {cfg.classifier_c:g}{weights})"
                row = {"encoder": name, "representation": label, "correction": cfg.correction if cfg.dense else "-",
                       "lexical weight": cfg.lexical_weight, "decision": decision} | {
                    k: v for k, v in r.items() if not k.startswith("_")}
                rows.append(row)
                if name == grounding_config().encoder:
                    results[(cfg.decision, g_index)] = (row, r)
                key = (r["_dev_key"], -r["_dev_log_loss"], -e_index, -g_index)
                if best_any is None or key > best_any[0]:
                    best_any = (key, row)
                if eligible and (best is None or key > best[0]):
                    chosen = GroundingConfig(**(asdict(cfg) | {"accept_threshold": r["accept_threshold"]}))
                    best = (key, name, encoder, chosen, r, row)
        if best is None:
            raise EncoderError(f"no encoder within {self.max_parameters_m} M parameters could be built: "
                               f"{skipped}, {latency}")
        _, best_name, best_encoder, best_cfg, best_result, best_row = best
        if best_cfg.decision != "margin":
            best_cfg = replace(best_cfg, held_threshold=self.within_table(best_encoder, best_cfg, dev, test, out_dir))
        chance = {"encoder": "chance (uniform over 8 gases)", "representation": "-", "correction": "-",
                  "lexical weight": None, "test top-1": f"{sum(r.gas not in (AIR, NONE) for r in test) / 8:.1f}"
                  f"/{sum(r.gas not in (AIR, NONE) for r in test)}"}
        columns = ["encoder", "representation", "correction", "lexical weight", "decision", "dev decisions",
                   "dev top-1", "test top-1", "test top-2", "test air", "accept_threshold", "test accepted correct",
                   "test air false accepts", "test outside false accepts", "test decisions"]
        write_table(out_dir, rows + [chance], columns,
                    "Grounding on the protocol-written requests (test split; 8 gases, air and outside requests).",
                    "tab:language_requests", name="requests_table")
        write_csv(out_dir / "latency.csv", latency)
        self.write_curves(out_dir, results)
        self.write_cases(out_dir / "per_case_requests.csv", best_name, best_result)
        default = grounding_config()
        selection = asdict(best_cfg)
        configured = asdict(default)
        agrees = all(selection[k] == configured[k] for k in selection)
        (out_dir / "selection.md").write_text(
            "# Grounding selection (development split only)\n\n"
            "Rule: most correct development decisions (a gas request accepted as its gas; an air or outside "
            "request given no goal); ties by development top-1 over the 8 gases, then top-2, then the lower "
            "out-of-sample log loss of the open-set classifier (margin rows have none and come after), then the "
            "earlier encoder in the suite's list, then the earlier (simpler) grid entry. Classifier rows score the "
            f"development split by {self.folds}-fold cross-validation. Only encoders of at most "
            f"{self.max_parameters_m:g} M parameters are eligible (the 50 ms-per-request budget; measured in "
            "latency.md and by `python -m benchmarks language`). "
            "The acceptance threshold is calibrated on the same split (unnamed requests: most correct "
            f"decisions with at most {self.max_false_accept_rate:.0%} of the air and outside requests accepted, "
            "then fewest false accepts).\n\n" + markdown_table([{"setting": k, "selected": selection[k],
                                                     "configured (conf/grounding/default.yaml)": configured[k]}
                                                    for k in selection], ["setting", "selected",
                                                                          "configured (conf/grounding/default.yaml)"])
            + f"\nThe configured default {'matches' if agrees else 'does NOT match'} the selection.\n\n"
            f"Selected row: {best_row}\n\nBest row of any encoder: {best_any[1]}\n\n"
            f"Latency per request: latency.md.\n\nSkipped encoders: {skipped or 'none'}\n")
        (out_dir / "selection.json").write_text(json.dumps({"selection": selection, "configured": configured,
                                                            "agrees": agrees, "best": best_row}, indent=1))
        if default_encoder is None:
            raise EncoderError(f"the default encoder {grounding_config().encoder!r} (conf/grounding/default.yaml) is "
                               f"not among the suite's available encoders: {skipped}")
        paper_rows, absent, relational = [], [], []
        if self.integrated:
            grounder = Grounder(default_encoder, default)  # the deployed grounding, fitted once
            paper_rows = self.paper_table(grounder, out_dir)
            absent = self.absent_test(grounder, out_dir)
            relational = self.relational_table(grounder, out_dir)
        self.write_comparison(out_dir, paper_rows, best_row, absent, latency, relational)
        return {"selection": selection, "agrees": agrees, "best": best_row}

    def within_table(self, encoder, cfg: GroundingConfig, dev: list[Request], test: list[Request],
                     out_dir: Path) -> float:
        """in_graph.md / .csv / .tex: the selected grounding within rooms of one to three gases
        (:mod:`smelldiff.eval.grounding_within`), catalogue-only against within the graph at the
        calibrated ``held_threshold``, which is returned."""
        grounder = Grounder(encoder, cfg)
        gases = [n for n in grounder.names if n != AIR]
        scored = {"development": fold_scores(grounder, dev, self.folds, contiguous=True),
                  "test": grounder.decision_scores([r.query for r in test])}
        decisions = {split: RoomDecisions(grounder, list(zip(rs, grounder.ground_many([r.query for r in rs],
                                                                                     scored[split]), strict=True)),
                                          gases)
                     for split, rs in (("development", dev), ("test", test))}
        tau = decisions["development"].calibrate(self.max_false_accept_rate)
        rows = []
        for split, d in decisions.items():
            for rule, t in (("catalogue only", None), (f"within the graph (held_threshold {tau:g})", tau)):
                r = d.rates(t)
                rows.append({"split": split, "rule": rule, "gas requests": r["gas requests"],
                             "other requests": r["other requests"]} | {
                    f"{k} %": round(100 * r[k], 2) for k in ("right", "wrong", "absent gas accepted",
                                                             "air and outside accepted", "false accepts")})
        write_table(out_dir, rows, list(rows[0]), "Grounding within rooms of one to three of the eight gases (every "
                    "unnamed request against all 92 such rooms; rates are means over requests). Development "
                    f"split: {self.folds} contiguous cross-validation folds; held_threshold calibrated there, at "
                    f"most {self.max_false_accept_rate:.0%} false accepts.", "tab:language_in_graph", name="in_graph")
        return tau

    @staticmethod
    def write_curves(out_dir: Path, results: dict) -> None:
        """rejection_curve.csv / .png: the default encoder's best margin row and best classifier row
        (by development decisions), each with its calibrated point."""
        curves, chosen, rows = {}, {}, []
        for decision in ("margin", "verifier", "classifier"):
            mine = [(k, v) for k, v in results.items() if k[0] == decision]
            if not mine:
                continue
            (_, g_index), (row, r) = max(mine, key=lambda kv: (kv[1][1]["_dev_key"], -kv[1][1]["_dev_log_loss"],
                                                               -kv[0][1]))
            label = f"{row['decision']}, lexical {row['lexical weight']:g}"
            curves[label] = r["_curve"]
            point = min(r["_curve"], key=lambda c: abs(c["threshold"] - row["accept_threshold"])
                        if c["threshold"] >= row["accept_threshold"] else np.inf)
            chosen[label] = (point["air and outside accepted"], point["accepted correct"])
            rows += [{"decision": label} | c | {"calibrated": c is point} for c in r["_curve"]]
        write_csv(out_dir / "rejection_curve.csv", rows)
        rejection_figure(curves, chosen, out_dir / "rejection_curve.png")

    @staticmethod
    def latency(name: str, encoder, test: list[Request]) -> dict:
        """Per-request latency of the default grounding on new (uncached) texts, one torch thread,
        after one warm-up."""
        import torch

        grounder = Grounder(encoder, grounding_config())
        grounder.ground("a warm-up request that is not in any set")
        threads = torch.get_num_threads()
        torch.set_num_threads(1)
        times = []
        try:
            for r in test:
                text = r.query + " please"  # never encoded before: the encoder's cache cannot answer it
                t0 = time.perf_counter()
                grounder.ground(text)
                times.append((time.perf_counter() - t0) * 1e3)
        finally:
            torch.set_num_threads(threads)
        return {"encoder": name, "parameters_M": round(encoder.n_parameters() / 1e6, 1),
                "query_ms_median": round(float(np.median(times)), 2),
                "query_ms_p95": round(float(np.percentile(times, 95)), 2)}

    @staticmethod
    def write_cases(path: Path, encoder: str, result: dict) -> None:
        rows = []
        for split in ("dev", "test"):
            for r, a in result[f"_{split}_answers"]:
                rows.append({"split": split, "encoder": encoder, "query": r.query, "style": r.style, "expected": r.gas,
                             "answer": a.gas, "accepted": a.accepted, "named": ";".join(a.named),
                             "margin": None if a.margin is None else round(a.margin, 4),
                             "top3": "; ".join(f"{g} {s:.3f}" for g, s in a.ranking[:3]), "reason": a.reason})
        write_csv(path, rows)

    def paper_table(self, grounder: Grounder, out_dir: Path) -> list[dict]:
        sets = language_config()
        encoder = grounder.encoder
        graph = peak_scene_graph(self.world, self.speed, self.sources, encoder, self.seed, self.sweep, self.filament)
        graph.save(out_dir / f"graph_{encoder.name}.json")
        rows, cases = [], []
        correct = 0
        for item in sets["integrated"]:
            got = graph.query(item["query"], grounder)
            ok = (got["absent"] and got["gas"] == item["gas"]) if item.get("absent") else (
                got["gas"] == item["gas"] and got["accepted"] and not got["absent"])
            correct += ok
            cases.append({"evaluation": "integrated query test", "representation": "pipeline (default grounding)",
                          "query": item["query"], "expected": item["gas"], "predicted": got["gas"],
                          "correct": bool(ok), "reason": got["reason"]})
        rows.append({"evaluation": "integrated query test", "representation": "pipeline descriptions",
                     "encoder": encoder.name, "correct / total": f"{correct}/{len(sets['integrated'])}"})
        for split, name in (("development", "probe development"), ("held_out", "probe held-out")):
            items = sets[split]
            settings = dict(PAPER_SETTINGS) | {"our default grounding": None}
            for label, setting in settings.items():
                g = grounder if setting is None else Grounder(encoder, grounding_config(
                    "paper", representation=setting[0], correction=setting[1]))
                if setting is None:
                    top = [a.ranking[0][0] for a in g.ground_many([q["query"] for q in items])]
                else:  # the paper's protocol: the dense encoder alone ranks
                    top = [g.names[int(np.argmax(s))] for s in g.scores([q["query"] for q in items])]
                hits = sum(t == q["gas"] for t, q in zip(top, items, strict=True))
                cases += [{"evaluation": name, "representation": label, "query": q["query"], "expected": q["gas"],
                           "predicted": t, "correct": t == q["gas"]} for t, q in zip(top, items, strict=True)]
                rows.append({"evaluation": name, "representation": label, "encoder": encoder.name,
                             "correct / total": f"{hits}/{len(items)}"})
        write_table(out_dir, rows, ["evaluation", "representation", "encoder", "correct / total"],
                    "Language evaluation sets remain separate (candidates: 8 gases + air).", "tab:language")
        write_csv(out_dir / "per_case.csv", cases)
        self._graph = graph
        return rows

    def absent_test(self, grounder: Grounder, out_dir: Path) -> list[dict]:
        """Requests for gases the graph lacks: test-split requests (named or not) and one request
        per catalogue name or synonym of each missing gas. None may get a goal."""
        graph = self._graph
        held = set(graph.gases())
        items = [(r.query, r.gas, "test split") for r in requests("test") if r.gas not in held | {AIR, NONE}]
        for name, gas in gas_catalogue().items():
            if name in held:
                continue
            for term in dict.fromkeys([gas.display_name, gas.formula, *gas.synonyms]):
                items.append((f"take me to the {term}", name, "named (vocabulary)"))
        rows = []
        for text, gas, kind in items:
            got = graph.query(text, grounder)
            rows.append({"kind": kind, "query": text, "expected": gas, "answer": got["gas"], "absent": got["absent"],
                         "accepted": got["accepted"], "goal": got["goal"],
                         "false_accept": got["goal"] is not None, "reason": got["reason"]})
        write_csv(out_dir / "absent_cases.csv", rows)
        return rows

    @staticmethod
    def relational_table(grounder: Grounder, out_dir: Path) -> list[dict]:
        """relations_table.md / .csv / .tex and per_case_relations.csv (item 5 of the module docstring)."""
        scenes, items = relational_set()
        graphs = {name: scene_graph(scene, grounder.encoder) for name, scene in scenes.items()}
        cases = []
        for r in items:
            for method, use_where in (("ours (relational)", True), ("where-blind (strongest zone)", False)):
                got = graphs[r.scene].query(r.query, grounder, use_where=use_where)
                answer = got["zone"] or "none"
                cases.append({"split": r.split, "scene": r.scene, "query": r.query, "expected": r.zone,
                              "method": method, "answer": answer, "correct": answer == r.zone,
                              "where": got["where"], "reason": got["reason"]})
        def share(group):
            return f"{sum(c['correct'] for c in group)}/{len(group)}"

        rows = []
        for split in ("development", "test"):
            for method in ("ours (relational)", "where-blind (strongest zone)"):
                sel = [c for c in cases if c["split"] == split and c["method"] == method]
                possible = [c for c in sel if c["expected"] != "none"]
                impossible = [c for c in sel if c["expected"] == "none"]
                rows.append({"split": split, "method": method, "requests": len(sel), "correct zone": share(possible),
                             "impossible answered as such": share(impossible), "all correct": share(sel)})
        write_table(out_dir, rows, list(rows[0]), "Requests that say where: six multi-leak scenes "
                    "(conf/language/relations.yaml), the zone picked, against the where-blind baseline.",
                    "tab:language_relations", name="relations_table")
        write_csv(out_dir / "per_case_relations.csv", cases)
        return rows

    @staticmethod
    def write_comparison(out_dir: Path, paper_rows: list[dict], best_row: dict, absent: list[dict],
                         latency: list[dict], relational: list[dict]) -> None:
        ours = {(r["evaluation"], r["representation"]): r["correct / total"] for r in paper_rows}
        comparison = [{"evaluation": e, "representation": r, "paper (CLIP)": p, "ours": ours.get((e, r))}
                      for e, r, p in PAPER]
        comparison += [{"evaluation": e, "representation": "our default grounding", "paper (CLIP)": None,
                        "ours": ours.get((e, "our default grounding"))}
                       for e in ("probe development", "probe held-out")]
        text = ("# Language grounding: paper vs ours\n\nPaper: CLIP text embeddings on its own query sets; ours: "
                "conf/language/queries.yaml (paper protocol) and conf/language/requests.yaml (our larger, "
                "protocol-written set). Counts compare like-for-like protocols, not identical queries.\n\n"
                + markdown_table(comparison, list(comparison[0])) if comparison else "")
        text += ("\n## Protocol-written requests, selected configuration (test split)\n\n"
                 + markdown_table([best_row], list(best_row)))
        for kind in ("test split", "named (vocabulary)"):
            rows = [r for r in absent if r["kind"] == kind]
            if rows:
                text += (f"\nAbsent gases ({kind}): {sum(r['false_accept'] for r in rows)} false accepts "
                         f"(a goal returned) in {len(rows)} requests; {sum(r['absent'] for r in rows)} answered "
                         "`absent` with the gas named.\n")
        if relational:
            text += "\n## Requests that say where (relations_table.md)\n\n" + markdown_table(
                relational, list(relational[0]))
        text += ("\nLatency per request (one torch thread) and model size: latency.md (timings are kept out of "
                 "the tables, which are reproducible byte for byte).\n")
        (out_dir / "paper_vs_ours.md").write_text(text)
        (out_dir / "latency.md").write_text("# Grounding latency per new request (one torch thread) and model size\n\n"
                                            + markdown_table(latency, list(latency[0])))
