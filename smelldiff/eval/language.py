"""Suite ``language``: grounding evaluations (paper Table "Language evaluation", and beyond).

1. The paper's table on its protocol (conf/language/queries.yaml): the integrated query test
   against a swept scene graph, and the small development / held-out probes scored by the dense
   encoder alone with bare names, enriched descriptions and enriched + NNN.
2. Our table on the protocol-written requests (conf/language/requests.yaml; development and test
   splits): every available encoder x representation x hubness correction x lexical weight, plus
   the lexical-only (BM25) baseline and chance. Top-1 and top-2 over the 8 gases, air requests,
   and, with an acceptance threshold calibrated on the development split, the false accepts on
   requests outside the catalogue.
3. The selection: the configuration with the most correct development decisions (a gas request
   accepted as its gas, an air or outside request given no goal; ties: top-1, top-2, then the
   earlier encoder and the simpler grid entry) and its calibrated threshold, compared with
   conf/grounding/default.yaml; latency per request and model size per encoder.
4. Absent gases against the graph (which holds three of the eight): requests for the other five
   must never get a goal.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig, as_filament_config
from smelldiff.dispersion.gases import gas_catalogue
from smelldiff.eval.tables import markdown_table, write_csv, write_table
from smelldiff.flow.backends import BuiltinFlow
from smelldiff.graph.encoders import EncoderError, build_encoder
from smelldiff.graph.grounding import AIR, Grounder, GroundingConfig, grounding_config, language_config
from smelldiff.graph.olfactory_graph import OlfactoryGraph
from smelldiff.graph.request_set import NONE, Request, requests
from smelldiff.mapping.estimators import smoothed_peak
from smelldiff.mapping.zones import ZoneConfig, extract_zones
from smelldiff.sensing.sweep import SweepConfig, run_sweep
from smelldiff.world.coverage import serpentine_path
from smelldiff.world.room import load_room

PAPER = [("integrated query test", "pipeline descriptions", "7/9"), ("probe development", "enriched descriptions",
         "8/9"), ("probe held-out", "bare names", "3/10"), ("probe held-out", "enriched descriptions", "3/10"),
         ("probe held-out", "enriched + NNN", "5/10")]
PAPER_SETTINGS = {"bare names": ("bare", "none"), "enriched descriptions": ("enriched", "none"),
                  "enriched + NNN": ("enriched", "nnn")}
REPRESENTATIONS = [("bare", "max"), ("enriched", "max"), ("ensemble", "max"), ("ensemble", "mean")]


def build_scene_graph(world: str, speed: float, sources: dict, encoder, seed: int, sweep: dict | None = None,
                      filament: dict | None = None, zones: dict | None = None, lane_spacing: float = 0.5,
                      flow=None, return_maps: bool = False, correction=None):
    """Sweep the room with one leak per gas and build the graph (smoothed-peak source per zone).
    ``flow``: a flow backend (``conf/flow/``); by default the built-in solver at inlet ``speed``.
    ``correction``: a CorrectionModel; each estimate then passes its gate (inlet ``speed``).
    With ``return_maps``: (graph, {gas: SweepMap})."""
    room = load_room(world)
    flow_field = (flow or BuiltinFlow(speed=speed)).solve(room)
    domain = DispersionDomain.build(room, flow_field)
    path = serpentine_path(room, lane_spacing=lane_spacing)
    maps, _ = run_sweep(domain, {g: np.asarray(p, dtype=float)[None] for g, p in sources.items()}, path,
                        SweepConfig(**(sweep or {})), as_filament_config(filament), seed)
    zcfg = ZoneConfig(**(zones or {}))
    found, estimates = {}, {}
    for gas, m in maps.items():
        zs, smooth = extract_zones(m, zcfg)
        found[gas] = zs
        if zs:
            estimates[gas] = [smoothed_peak(zs[0], smooth)]
    provenance = {"world": world, "inlet_speed": speed, "sources": sources, "seed": seed, "sweep": sweep or {}}
    corrections = None
    if correction is not None:
        corrections = {f"{gas}/{est.zone}": correction.correct(est.position, speed, flow_field, room.boxes(planar=True))
                       for gas, (est,) in estimates.items()}
    graph = OlfactoryGraph.build(room, found, estimates, encoder, provenance, corrections)
    return (graph, maps) if return_maps else graph


def outcome(request: Request, answer) -> dict:
    """Correctness of one catalogue-level answer: top-1 / top-2 of the ranking (gas and air
    requests), and the decision (a gas request accepted as its gas, an air or outside request not
    accepted as any gas)."""
    top = answer.top(2)
    decided = answer.gas == request.gas and answer.accepted if request.gas not in (AIR, NONE) else not answer.accepted
    return {"top1": top[0] == request.gas, "top2": request.gas in top, "decision": bool(decided),
            "false_accept": bool(answer.accepted and answer.gas != request.gas)}


def calibrate_threshold(margins: np.ndarray, wants_accept: np.ndarray, right_gas: np.ndarray) -> float:
    """The margin-over-air threshold that maximises correct decisions on unnamed requests.

    margins: (N,) winner's margin over air; wants_accept: (N,) the request is for a gas;
    right_gas: (N,) the ranked winner is the expected gas. Ties: fewest false accepts, then the
    lowest threshold. Candidates lie midway between sorted margins."""
    m = np.sort(np.unique(margins))
    candidates = np.concatenate([[m[0] - 1.0], (m[:-1] + m[1:]) / 2, [m[-1] + 1.0]]) if len(m) else np.array([0.0])
    best = None
    for tau in candidates:
        accept = margins >= tau
        correct = np.sum(accept & wants_accept & right_gas) + np.sum(~accept & ~wants_accept)
        false = np.sum(accept & ~(wants_accept & right_gas))
        key = (-int(correct), int(false), float(tau))
        if best is None or key < best[0]:
            best = (key, float(tau))
    return round(best[1], 4)


@dataclass
class LanguageSuite:
    encoders: list[dict]
    grounding: GroundingConfig  # conf/grounding/default.yaml (the grid varies it)
    corrections: list[str]
    lexical_weights: list[float]
    world: str
    speed: float
    sources: dict
    sweep: dict
    filament: FilamentConfig | dict  # conf/dispersion/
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
                                       "lexical_weight": float(w), "dense": True})
        out.append(base | {"representation": "ensemble", "aggregate": "max", "correction": "none",
                           "lexical_weight": 1.0, "dense": False})
        return out

    def evaluate(self, encoder, cfg: GroundingConfig, dev: list[Request], test: list[Request]) -> dict:
        grounder = Grounder(encoder, cfg)
        scores = {split: grounder.scores([r.query for r in rs]) for split, rs in (("dev", dev), ("test", test))}
        dev_answers = grounder.ground_many([r.query for r in dev], scores["dev"])
        unnamed = [(r, a) for r, a in zip(dev, dev_answers, strict=True) if not a.named and r.gas != AIR]
        tau = calibrate_threshold(np.array([a.margin for _, a in unnamed]),
                                  np.array([r.gas != NONE for r, _ in unnamed]),
                                  np.array([a.ranking[0][0] == r.gas for r, a in unnamed]))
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
                    f"{split} outside false accepts": f"{sum(x['false_accept'] for x in outside)}/{len(outside)}",
                    f"{split} decisions": f"{sum(x['decision'] for x in res)}/{len(res)}",
                    f"_{split}_key": (sum(x["decision"] for x in res), sum(x["top1"] for x in gas),
                                      sum(x["top2"] for x in gas)),
                    f"_{split}_answers": list(zip(rs, got, strict=True))}
        return row

    def run(self, out_dir: str | Path) -> dict:
        out_dir = Path(out_dir)
        dev, test = requests("development"), requests("test")
        rows, skipped, latency, best, best_any = [], [], [], None, None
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
                row = {"encoder": name, "representation": label, "correction": cfg.correction if cfg.dense else "-",
                       "lexical weight": cfg.lexical_weight} | {k: v for k, v in r.items() if not k.startswith("_")}
                rows.append(row)
                key = (r["_dev_key"], -e_index, -g_index)
                if best_any is None or key > best_any[0]:
                    best_any = (key, row)
                if eligible and (best is None or key > best[0]):
                    chosen = GroundingConfig(**(asdict(cfg) | {"accept_threshold": r["accept_threshold"]}))
                    best = (key, name, encoder, chosen, r, row)
        if best is None:
            raise EncoderError(f"no encoder within {self.max_parameters_m} M parameters could be built: "
                               f"{skipped}, {latency}")
        _, best_name, best_encoder, best_cfg, best_result, best_row = best
        chance = {"encoder": "chance (uniform over 8 gases)", "representation": "-", "correction": "-",
                  "lexical weight": None, "test top-1": f"{sum(r.gas not in (AIR, NONE) for r in test) / 8:.1f}"
                  f"/{sum(r.gas not in (AIR, NONE) for r in test)}"}
        columns = ["encoder", "representation", "correction", "lexical weight", "dev decisions", "dev top-1",
                   "test top-1", "test top-2", "test air", "accept_threshold", "test accepted correct",
                   "test outside false accepts", "test decisions"]
        write_table(out_dir, rows + [chance], columns,
                    "Grounding on the protocol-written requests (test split; 8 gases, air and outside requests).",
                    "tab:language_requests", name="requests_table")
        write_csv(out_dir / "latency.csv", latency)
        self.write_cases(out_dir / "per_case_requests.csv", best_name, best_result)
        default = grounding_config()
        selection = asdict(best_cfg)
        configured = asdict(default)
        agrees = all(selection[k] == configured[k] for k in selection)
        (out_dir / "selection.md").write_text(
            "# Grounding selection (development split only)\n\n"
            "Rule: most correct development decisions (a gas request accepted as its gas; an air or outside "
            "request given no goal); ties by development top-1 over the 8 gases, then top-2, then the earlier "
            "encoder in the suite's list, then the earlier (simpler) grid entry. Only encoders of at most "
            f"{self.max_parameters_m:g} M parameters are eligible (the 50 ms-per-request budget; measured in "
            "latency.md and by `python -m benchmarks language`). "
            "The acceptance threshold is calibrated on the same split (unnamed requests: most correct "
            "decisions, then fewest false accepts).\n\n" + markdown_table([{"setting": k, "selected": selection[k],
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
        paper_rows = self.paper_table(default_encoder, out_dir) if self.integrated else []
        absent = self.absent_test(default_encoder, default, out_dir) if self.integrated else []
        self.write_comparison(out_dir, paper_rows, best_row, absent, latency)
        return {"selection": selection, "agrees": agrees, "best": best_row}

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

    def paper_table(self, encoder, out_dir: Path) -> list[dict]:
        sets = language_config()
        graph = build_scene_graph(self.world, self.speed, self.sources, encoder, self.seed, self.sweep, self.filament)
        graph.save(out_dir / f"graph_{encoder.name}.json")
        grounder = Grounder(encoder, grounding_config())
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
                cfg = grounding_config() if setting is None else grounding_config(
                    "paper", representation=setting[0], correction=setting[1])
                g = Grounder(encoder, cfg)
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

    def absent_test(self, encoder, cfg: GroundingConfig, out_dir: Path) -> list[dict]:
        """Requests for gases the graph lacks: test-split requests (named or not) and one request
        per catalogue name or synonym of each missing gas. None may get a goal."""
        graph = self._graph
        held = set(graph.gases())
        grounder = Grounder(encoder, cfg)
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
    def write_comparison(out_dir: Path, paper_rows: list[dict], best_row: dict, absent: list[dict],
                         latency: list[dict]) -> None:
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
        text += ("\nLatency per request (one torch thread) and model size: latency.md (timings are kept out of "
                 "the tables, which are reproducible byte for byte).\n")
        (out_dir / "paper_vs_ours.md").write_text(text)
        (out_dir / "latency.md").write_text("# Grounding latency per new request (one torch thread) and model size\n\n"
                                            + markdown_table(latency, list(latency[0])))
