"""OlfactoryGraph: Environment -> Zone -> Source nodes with text embeddings, saved as versioned JSON.

Zones keep their gas, cells, area, peak, description and its embedding; each zone's Source node
keeps the estimate, the method, whether a correction was applied, and provenance. Embeddings are
stored with the encoder's name and dimension; querying a graph with another encoder is an error.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smelldiff.dispersion.gases import get_gas
from smelldiff.graph.encoders import TextEncoder
from smelldiff.graph.grounding import AIR, Scorer, language_config, named_gases
from smelldiff.mapping.estimators import SourceEstimate
from smelldiff.mapping.zones import Zone
from smelldiff.npz_files import read_json_document
from smelldiff.world.room import Room

GRAPH_SCHEMA = "smelldiff.olfactory_graph"
GRAPH_VERSION = 1


class GraphFileError(ValueError):
    """A graph file that is missing, corrupt, of another schema or version, or inconsistent."""


class EncoderMismatchError(ValueError):
    """A graph queried with an encoder other than the one that embedded it."""


@dataclass
class SourceNode:
    estimate: list[float]  # [x, y] or [x, y, z] m
    method: str
    corrected: bool = False
    provenance: dict = field(default_factory=dict)


@dataclass
class ZoneNode:
    id: str
    gas: str
    cells: list[list[int]]  # [iy, ix]
    area: float  # m^2
    peak: float  # ppm
    peak_position: list[float]
    mean: float
    description: str
    embedding: list[float]
    source: SourceNode


@dataclass
class OlfactoryGraph:
    environment: dict
    encoder: dict  # {"name", "dim"}
    zones: list[ZoneNode] = field(default_factory=list)

    @classmethod
    def build(cls, room: Room, zones: dict[str, list[Zone]], estimates: dict[str, SourceEstimate],
              encoder: TextEncoder, provenance: dict | None = None) -> OlfactoryGraph:
        """One ZoneNode per gas's strongest zone with its estimate (gases without a zone are left out)."""
        graph = cls({"name": room.name, "size": [float(v) for v in room.size], "resolution": room.resolution,
                     "room_hash": room.content_hash()}, {"name": encoder.name, "dim": int(encoder.dim)})
        for gas, gas_zones in zones.items():
            if not gas_zones or gas not in estimates:
                continue
            z, est = gas_zones[0], estimates[gas]
            description = get_gas(gas).description
            graph.zones.append(ZoneNode(
                f"{gas}/{z.index}", gas, z.cells.tolist(), float(z.area), float(z.peak), z.peak_position.tolist(),
                float(z.mean), description, encoder.encode([description])[0].astype(float).tolist(),
                SourceNode([float(v) for v in est.position], est.method, False, dict(provenance or {}))))
        return graph

    def gases(self) -> list[str]:
        return [z.gas for z in self.zones]

    def to_json(self) -> dict:
        def zone(z: ZoneNode) -> dict:
            return {**{k: getattr(z, k) for k in ("id", "gas", "cells", "area", "peak", "peak_position", "mean",
                                                  "description", "embedding")},
                    "source": {"estimate": z.source.estimate, "method": z.source.method,
                               "corrected": z.source.corrected, "provenance": z.source.provenance}}

        return {"schema": GRAPH_SCHEMA, "version": GRAPH_VERSION, "environment": self.environment,
                "encoder": self.encoder, "zones": [zone(z) for z in self.zones]}

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(self.to_json(), indent=1))
        return path

    def check_encoder(self, encoder: TextEncoder) -> None:
        if encoder.name != self.encoder["name"] or encoder.dim != self.encoder["dim"]:
            raise EncoderMismatchError(
                f"graph embeddings come from encoder {self.encoder['name']!r} ({self.encoder['dim']}-d), "
                f"not {encoder.name!r} ({encoder.dim}-d): rebuild the graph or query with --encoder "
                f"{self.encoder['name']}")

    def query(self, text: str, encoder: TextEncoder, nnn: bool = True, accept_margin: float = 0.0) -> dict:
        """Ground ``text`` to one zone's source.

        Returns {"gas", "zone", "goal": [x, y], "score", "absent", "accepted", "reason"}: a request that
        names a catalogue gas the graph lacks is ``absent`` with that gas named; one that names a
        held gas goes to it; otherwise the zones (plus air) are ranked by NNN-corrected cosine and
        the winner is accepted when it beats air by ``accept_margin`` (air-contrastive threshold).
        """
        self.check_encoder(encoder)
        named = named_gases(text)
        held = set(self.gases())
        missing = [g for g in named if g not in held]
        present = [g for g in named if g in held]
        if missing and not present:
            return {"gas": missing[0], "zone": None, "goal": None, "score": None, "absent": True,
                    "accepted": False, "reason": f"the graph holds no {missing[0]} zone (holds: {sorted(held)})"}
        candidates = {z.id: np.asarray(z.embedding, dtype=np.float32) for z in self.zones}
        candidates[AIR] = encoder.encode([language_config()["air"]["description"]])[0]
        scorer = Scorer(encoder, candidates, nnn=nnn)
        row = scorer.scores([text])[0]
        scores = dict(zip(scorer.names, row.tolist(), strict=True))
        if len(present) == 1:
            best = next(z.id for z in self.zones if z.gas == present[0])
            reason = f"the request names {present[0]}"
        else:
            best = max((n for n in scorer.names if n != AIR), key=scores.get, default=None)
            reason = "highest corrected similarity"
        if best is None:
            return {"gas": None, "zone": None, "goal": None, "score": None, "absent": False, "accepted": False,
                    "reason": "the graph has no zones"}
        accepted = bool(present) or scores[best] - scores[AIR] >= accept_margin
        zone = next(z for z in self.zones if z.id == best)
        return {"gas": zone.gas, "zone": zone.id, "goal": zone.source.estimate[:2], "score": scores[best],
                "absent": False, "accepted": accepted,
                "reason": reason if accepted else "no zone beats the no-gas (air) candidate"}


def _require(cond: bool, path, msg: str) -> None:
    if not cond:
        raise GraphFileError(f"{path}: {msg}")


def load_graph(path: str | Path) -> OlfactoryGraph:
    """Read and validate a graph JSON; :class:`GraphFileError` names the file and the problem."""
    path = Path(path)
    data = read_json_document(path, GraphFileError, "graph")
    _require(isinstance(data, dict) and data.get("schema") == GRAPH_SCHEMA, path, f"not a {GRAPH_SCHEMA} file")
    _require(data.get("version") == GRAPH_VERSION, path,
             f"schema version {data.get('version')} is not supported ({GRAPH_VERSION})")
    for key in ("environment", "encoder", "zones"):
        _require(key in data, path, f"missing key {key!r}")
    enc = data["encoder"]
    _require(isinstance(enc, dict) and {"name", "dim"} <= set(enc), path, "encoder needs name and dim")
    zones = []
    for i, z in enumerate(data["zones"]):
        needed = {"id", "gas", "cells", "area", "peak", "peak_position", "mean", "description", "embedding", "source"}
        _require(isinstance(z, dict) and needed <= set(z), path, f"zones[{i}] lacks {sorted(needed - set(z))}")
        emb = z["embedding"]
        _require(len(emb) == enc["dim"], path, f"zones[{i}].embedding has {len(emb)} values, encoder dim is "
                                                f"{enc['dim']}")
        _require(all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in emb), path,
                 f"zones[{i}].embedding has non-numeric or non-finite values")
        norm = math.sqrt(sum(v * v for v in emb))
        _require(abs(norm - 1.0) <= 1e-3, path, f"zones[{i}].embedding has norm {norm:.6g}; encoders write unit "
                                                 "vectors, so a scaled one would win every query")
        s = z["source"]
        _require(isinstance(s, dict) and {"estimate", "method"} <= set(s), path, f"zones[{i}].source is incomplete")
        est = s["estimate"]
        size = data["environment"].get("size", [math.inf] * 3) if isinstance(data["environment"], dict) else []
        _require(isinstance(est, list) and len(est) in (2, 3)
                 and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in est),
                 path, f"zones[{i}].source.estimate must be 2 or 3 finite numbers (m), got {est!r:.80}")
        _require(all(0 <= v <= lim for v, lim in zip(est[:2], size[:2], strict=False)), path,
                 f"zones[{i}].source.estimate {est[:2]} lies outside the room {size[:2]} m")
        zones.append(ZoneNode(z["id"], z["gas"], z["cells"], z["area"], z["peak"], z["peak_position"], z["mean"],
                              z["description"], emb, SourceNode(s["estimate"], s["method"], s.get("corrected", False),
                                                                s.get("provenance", {}))))
    return OlfactoryGraph(data["environment"], enc, zones)
