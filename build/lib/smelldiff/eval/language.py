"""Suite ``language``: the paper's language evaluations, kept separate (Table "Language evaluation").

integrated query test: requests against an olfactory graph built from a multi-gas sweep;
probe development / held-out: top-1 over the catalogue's 8 gases plus air, with bare names,
enriched descriptions, and enriched descriptions + NNN, for every available encoder.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.eval.tables import markdown_table, write_csv, write_table
from smelldiff.flow.backends import BuiltinFlow
from smelldiff.graph.encoders import build_encoder
from smelldiff.graph.grounding import language_config, probe_scorer
from smelldiff.graph.olfactory_graph import OlfactoryGraph
from smelldiff.mapping.estimators import smoothed_peak
from smelldiff.mapping.zones import ZoneConfig, extract_zones
from smelldiff.sensing.sweep import SweepConfig, run_sweep
from smelldiff.world.room import load_room
from smelldiff.world.sweep import serpentine_path

PAPER = [("integrated query test", "pipeline descriptions", "7/9"), ("probe development", "enriched descriptions",
         "8/9"), ("probe held-out", "bare names", "3/10"), ("probe held-out", "enriched descriptions", "3/10"),
         ("probe held-out", "enriched + NNN", "5/10")]
SETTINGS = {"bare names": ("bare", False), "enriched descriptions": ("enriched", False),
            "enriched + NNN": ("enriched", True)}


def build_scene_graph(world: str, speed: float, sources: dict, encoder, seed: int, sweep: dict | None = None,
                      filament: dict | None = None, zones: dict | None = None, lane_spacing: float = 0.5,
                      flow=None, return_maps: bool = False):
    """Sweep the room with one leak per gas and build the graph (smoothed-peak source per zone).
    ``flow``: a flow backend (``conf/flow/``); by default the built-in solver at inlet ``speed``.
    With ``return_maps``: (graph, {gas: SweepMap})."""
    room = load_room(world)
    domain = DispersionDomain.build(room, (flow or BuiltinFlow(speed=speed)).solve(room))
    path = serpentine_path(room, lane_spacing=lane_spacing)
    maps, _ = run_sweep(domain, {g: np.asarray(p, dtype=float)[None] for g, p in sources.items()}, path,
                        SweepConfig(**(sweep or {})), FilamentConfig(**(filament or {})), seed)
    zcfg = ZoneConfig(**(zones or {}))
    found, estimates = {}, {}
    for gas, m in maps.items():
        zs, smooth = extract_zones(m, zcfg)
        found[gas] = zs
        if zs:
            estimates[gas] = smoothed_peak(zs[0], smooth)
    provenance = {"world": world, "inlet_speed": speed, "sources": sources, "seed": seed, "sweep": sweep or {}}
    graph = OlfactoryGraph.build(room, found, estimates, encoder, provenance)
    return (graph, maps) if return_maps else graph


@dataclass
class LanguageSuite:
    encoders: list[dict] = field(default_factory=lambda: [{"name": "minilm"}])
    world: str = "reference_room"
    speed: float = 1.0
    sources: dict = field(default_factory=dict)
    sweep: dict = field(default_factory=dict)
    filament: dict = field(default_factory=dict)
    nnn_k: int = 12
    nnn_alpha: float = 1.0
    seed: int = 0

    def run(self, out_dir: str | Path) -> dict:
        out_dir = Path(out_dir)
        sets = language_config()
        rows, cases = [], []
        for enc_cfg in self.encoders:
            enc_cfg = dict(enc_cfg)
            if enc_cfg.get("name") == "clip" and not enc_cfg.get("pretrained"):
                continue  # no local CLIP checkpoint configured: that encoder is not available
            encoder = build_encoder(**enc_cfg)
            graph = build_scene_graph(self.world, self.speed, self.sources, encoder, self.seed, self.sweep,
                                      self.filament)
            graph.save(out_dir / f"graph_{encoder.name}.json")
            correct = 0
            for item in sets["integrated"]:
                got = graph.query(item["query"], encoder)
                ok = (got["absent"] and got["gas"] == item["gas"]) if item.get("absent") else (
                    got["gas"] == item["gas"] and got["accepted"] and not got["absent"])
                correct += ok
                cases.append({"encoder": encoder.name, "evaluation": "integrated query test",
                              "representation": "pipeline descriptions", "query": item["query"],
                              "expected": item["gas"], "predicted": got["gas"], "absent": got["absent"],
                              "correct": bool(ok), "reason": got["reason"]})
            rows.append({"evaluation": "integrated query test", "representation": "pipeline descriptions",
                         "encoder": encoder.name, "correct / total": f"{correct}/{len(sets['integrated'])}"})
            for split, name in (("development", "probe development"), ("held_out", "probe held-out")):
                for label, (representation, nnn) in SETTINGS.items():
                    scorer = probe_scorer(encoder, representation, nnn, self.nnn_k, self.nnn_alpha)
                    ranks = scorer.rank([q["query"] for q in sets[split]])
                    hits = 0
                    for q, ranking in zip(sets[split], ranks, strict=True):
                        hits += ranking[0][0] == q["gas"]
                        cases.append({"encoder": encoder.name, "evaluation": name, "representation": label,
                                      "query": q["query"], "expected": q["gas"], "predicted": ranking[0][0],
                                      "correct": ranking[0][0] == q["gas"],
                                      "top3": "; ".join(f"{g} {s:.3f}" for g, s in ranking[:3])})
                    rows.append({"evaluation": name, "representation": label, "encoder": encoder.name,
                                 "correct / total": f"{hits}/{len(sets[split])}"})
        write_table(out_dir, rows, ["evaluation", "representation", "encoder", "correct / total"],
                    "Language evaluation sets remain separate (candidates: 8 gases + air).", "tab:language")
        write_csv(out_dir / "per_case.csv", cases)
        ours = {(r["evaluation"], r["representation"]): r["correct / total"] for r in rows if r["encoder"] == "minilm"}
        comparison = [{"evaluation": e, "representation": r, "paper (CLIP)": p, "ours (minilm)": ours.get((e, r))}
                      for e, r, p in PAPER]
        comparison.append({"evaluation": "probe development", "representation": "enriched + NNN",
                           "paper (CLIP)": None, "ours (minilm)": ours.get(("probe development", "enriched + NNN"))})
        (out_dir / "paper_vs_ours.md").write_text(
            "# Language evaluation: paper vs ours\n\nPaper: CLIP text embeddings; ours: the embedded default "
            "encoder (all-MiniLM-L6-v2). Our query sets are in conf/language/queries.yaml (the paper's are not "
            "published), so counts compare like-for-like protocols, not identical queries.\n\n"
            + markdown_table(comparison, list(comparison[0])))
        return {"rows": rows}
