"""OlfactoryGraph: Environment -> Zone -> Source nodes with text embeddings, saved as versioned JSON.

Zones keep their gas, cells, area, peak, description and its embedding; each zone's Source node
keeps the estimate, the method, whether a correction was applied, the estimate's posterior
summary (source-term estimation: mode, covariance, credible region) and provenance. A gas may
have several zones (several leaks); a request for that gas is answered with all of them and the
goal of the strongest (the highest smoothed peak; the robot goes to the clearest evidence
first), unless the request says where ("the methane near the east outlet", "the stronger
one": :mod:`smelldiff.graph.relations`), which picks among them. Each zone keeps its relations to
the room's named places and to the other zones. Embeddings are stored with the encoder's name
and dimension; querying a graph with another encoder is an error.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smelldiff.dispersion.gases import get_gas
from smelldiff.graph.encoders import TextEncoder
from smelldiff.graph.grounding import AIR, Grounder
from smelldiff.graph.relations import parse_where, resolve_where, zone_relations
from smelldiff.mapping.estimators import SourceEstimate
from smelldiff.mapping.zones import Zone
from smelldiff.versioned_files import is_finite_number, read_json_document
from smelldiff.world.room import WALLS, Place, Room

GRAPH_SCHEMA = "smelldiff.olfactory_graph"
GRAPH_VERSION = 1


class GraphFileError(ValueError):
    """A graph file that is missing, corrupt, of another schema or version, or inconsistent."""


class EncoderMismatchError(ValueError):
    """A graph queried with an encoder other than the one that embedded it."""


@dataclass
class SourceNode:
    """``estimate``: the goal (the corrected estimate when a correction gate ran); ``raw``: the
    estimator's output before correction; ``gate``: the gate's inputs and decision."""

    estimate: list[float]  # [x, y] or [x, y, z] m
    method: str
    corrected: bool = False
    provenance: dict = field(default_factory=dict)
    raw: list[float] | None = None
    gate: dict | None = None
    posterior: dict | None = None  # SourcePosterior.summary() of a source-term estimate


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
    relations: dict = field(default_factory=dict)  # smelldiff.graph.relations.zone_relations


@dataclass
class OlfactoryGraph:
    environment: dict
    encoder: dict  # {"name", "dim"}
    zones: list[ZoneNode] = field(default_factory=list)

    @classmethod
    def build(cls, room: Room, zones: dict[str, list[Zone]], estimates: dict[str, list[SourceEstimate]],
              encoder: TextEncoder, provenance: dict | None = None,
              corrections: dict[str, dict] | None = None) -> OlfactoryGraph:
        """One ZoneNode per estimate ({gas: [one per zone, ``zone`` its index]}; zones without one
        are left out). ``corrections``: {zone id "gas/index": CorrectionModel.correct output}; that
        zone's goal becomes its corrected estimate, and the raw estimate and the gate's inputs are
        kept beside it."""
        places = room.places()
        graph = cls({"name": room.name, "size": [float(v) for v in room.size], "resolution": room.resolution,
                     "room_hash": room.content_hash(), "spawn": [float(v) for v in room.spawn[:2]],
                     "places": {n: {"kind": p.kind, "footprint": p.footprint.tolist(), "wall": p.wall}
                                for n, p in places.items()}},
                    {"name": encoder.name, "dim": int(encoder.dim)})
        for gas, gas_estimates in estimates.items():
            description = get_gas(gas).description
            embedding = encoder.encode([description])[0].astype(float).tolist()
            by_index = {z.index: z for z in zones.get(gas, [])}
            for est in gas_estimates:
                z = by_index[est.zone]
                zid = f"{gas}/{z.index}"
                graph.zones.append(ZoneNode(
                    zid, gas, z.cells.tolist(), float(z.area), float(z.peak), z.peak_position.tolist(),
                    float(z.mean), description, embedding, source_node(est, provenance, (corrections or {}).get(zid))))
        related = zone_relations(room.size, places, room.spawn[:2],
                                 [(z.id, np.asarray(z.source.estimate[:2]), z.peak) for z in graph.zones])
        for z in graph.zones:
            z.relations = related[z.id]
        return graph

    def places(self) -> dict[str, Place]:
        """The room's named places as the graph stores them."""
        return {n: Place(n, p["kind"], np.asarray(p["footprint"], dtype=float), p.get("wall"))
                for n, p in self.environment.get("places", {}).items()}

    def gases(self) -> list[str]:
        return [z.gas for z in self.zones]

    def to_json(self) -> dict:
        def zone(z: ZoneNode) -> dict:
            return {**{k: getattr(z, k) for k in ("id", "gas", "cells", "area", "peak", "peak_position", "mean",
                                                  "description", "embedding", "relations")},
                    "source": {"estimate": z.source.estimate, "method": z.source.method,
                               "corrected": z.source.corrected, "provenance": z.source.provenance,
                               "raw": z.source.raw, "gate": z.source.gate, "posterior": z.source.posterior}}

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

    def query(self, text: str, grounder: Grounder, use_where: bool = True) -> dict:
        """Ground ``text`` to one zone's source.

        Returns {"gas", "zone", "goal": [x, y] or None, "score", "absent", "accepted", "reason",
        "candidates", "zones", "relations", "where"}. A place phrase ("where",
        :func:`~smelldiff.graph.relations.parse_where`) is set apart and the rest grounded over the
        whole catalogue (``grounder``), and where that answer is not a gas the graph holds, within
        the graph's gases (:meth:`~smelldiff.graph.grounding.Grounder.within`), then: a gas the
        graph holds gives its zone's corrected source as the goal (with several zones of that gas,
        "zones" lists every one with its goal and peak, and the goal is the zone the place phrase
        picks, else the strongest; no zone fitting the phrase, not even the only one, gives no goal
        and says so); a catalogue gas the graph lacks gives ``absent`` with that gas named; air, or no confident
        match, gives no goal and the top candidates. "relations" are the chosen zone's.
        """
        self.check_encoder(grounder.encoder)
        places = self.places()
        where = parse_where(text, places)
        what = text if where is None else " ".join(text.replace(where.phrase, " ").split()) or text
        answer = grounder.ground(what)
        held = self.gases()
        candidates = [{"gas": g, "score": s} for g, s in answer.ranking[:3]]
        out = {"gas": answer.gas, "zone": None, "goal": None, "score": None, "absent": False, "accepted": False,
               "reason": answer.reason, "candidates": candidates, "zones": [], "relations": None,
               "where": None if where is None else where.phrase}
        inside = None if answer.accepted and answer.gas in held else grounder.within(answer, held)
        if answer.named:
            present = [g for g in answer.named if g in held]
            if not present:
                return out | {"gas": answer.named[0], "absent": True,
                              "reason": f"the graph holds no {answer.named[0]} zone (holds: {sorted(held)})"}
            gas = present[0]
        elif inside is not None and inside.accepted:
            gas, answer = inside.gas, inside
        elif answer.gas is None or answer.gas == AIR or not answer.accepted:
            return out
        elif answer.gas not in held:
            return out | {"absent": True, "reason": f"the request matches {answer.gas} ({answer.reason}), and the "
                                                    f"graph holds no {answer.gas} zone (holds: {sorted(held)})"}
        else:
            gas = answer.gas
        matching = sorted((z for z in self.zones if z.gas == gas), key=lambda z: -z.peak)
        listed = [{"zone": z.id, "goal": z.source.estimate[:2], "peak": z.peak} for z in matching]
        reason = answer.reason
        if where is not None and use_where:
            by_id = {z.id: z for z in matching}
            fitting = resolve_where(where, {z.id: z.relations for z in matching}, places,
                                    {z.id: z.peak for z in matching})
            if not fitting:
                return out | {"gas": gas, "zones": listed, "reason": f"no {gas} zone is {where.phrase!r} (zones: "
                              f"{', '.join(z.id for z in matching)})"}
            matching = [by_id[z] for z in fitting] + [z for z in matching if z.id not in fitting]
            reason = f"{answer.reason}; {where.phrase!r} picks {fitting[0]} of {len(listed)} {gas} zones"
        zone = matching[0]
        score = dict(answer.ranking).get(gas)
        return out | {"gas": gas, "zone": zone.id, "goal": zone.source.estimate[:2], "score": score,
                      "accepted": True, "reason": reason, "zones": listed, "relations": zone.relations}


def source_node(est: SourceEstimate, provenance: dict | None, correction: dict | None) -> SourceNode:
    raw = [float(v) for v in est.position]
    if correction is None:
        return SourceNode(raw, est.method, False, dict(provenance or {}), posterior=est.info.get("posterior"))
    return SourceNode([float(v) for v in correction["corrected"]], f"{est.method} + gated forward matching",
                      bool(correction["fires"]), dict(provenance or {}), raw,
                      {k: v for k, v in correction.items() if k not in ("raw", "corrected")})


def _require(cond: bool, path, msg: str) -> None:
    if not cond:
        raise GraphFileError(f"{path}: {msg}")


def _numbers(value, shape: tuple[int, ...]) -> bool:
    """``value`` is finite real numbers (no bools) of ``shape`` (() for one number)."""
    if not shape:
        return is_finite_number(value)
    return (isinstance(value, list) and len(value) == shape[0]
            and all(_numbers(v, shape[1:]) for v in value))


def load_graph(path: str | Path) -> OlfactoryGraph:
    """Read and validate a graph JSON; :class:`GraphFileError` names the file and the problem."""
    path = Path(path)
    data = read_json_document(path, GraphFileError, "graph")
    _require(isinstance(data, dict) and data.get("schema") == GRAPH_SCHEMA, path, f"not a {GRAPH_SCHEMA} file")
    _require(data.get("version") == GRAPH_VERSION, path,
             f"schema version {data.get('version')} is not supported ({GRAPH_VERSION})")
    for key in ("environment", "encoder", "zones"):
        _require(key in data, path, f"missing key {key!r}")
    env = data["environment"]
    size = env.get("size") if isinstance(env, dict) else None
    _require(isinstance(size, list) and len(size) in (2, 3) and all(
        is_finite_number(v) and v > 0 for v in size), path,
        f"environment.size must be the room's 2 or 3 extents in m (finite, > 0), got {size!r:.80}")
    enc = data["encoder"]
    _require(isinstance(enc, dict) and {"name", "dim"} <= set(enc) and isinstance(enc["name"], str)
             and isinstance(enc["dim"], int) and not isinstance(enc["dim"], bool) and enc["dim"] > 0, path,
             "encoder needs a name (text) and a dim (a whole number > 0)")
    places = env.get("places", {})
    _require(isinstance(places, dict), path, f"environment.places must map names to places, got {places!r:.80}")
    for name, place in places.items():
        _require(isinstance(place, dict) and isinstance(place.get("kind"), str)
                 and _numbers(place.get("footprint"), (2, 2)) and place.get("wall") in (None, *WALLS), path,
                 f"environment.places[{name!r}] needs a kind, a 2 x 2 footprint of finite numbers (m) and a wall "
                 f"(null or one of {list(WALLS)}), got {place!r:.80}")
    _require("spawn" not in env or _numbers(env["spawn"], (2,)) or _numbers(env["spawn"], (3,)), path,
             f"environment.spawn must be 2 or 3 finite numbers (m), got {env.get('spawn')!r:.80}")
    _require(isinstance(data["zones"], list), path, "zones must be a list")
    zones = []
    for i, z in enumerate(data["zones"]):
        needed = {"id", "gas", "cells", "area", "peak", "peak_position", "mean", "description", "embedding", "source"}
        _require(isinstance(z, dict) and needed <= set(z), path,
                 f"zones[{i}] lacks {sorted(needed - set(z)) if isinstance(z, dict) else sorted(needed)}")
        _require(isinstance(z["id"], str) and isinstance(z["gas"], str) and isinstance(z["description"], str), path,
                 f"zones[{i}]: id, gas and description must be text")
        _require(all(_numbers(z[k], ()) for k in ("area", "peak", "mean")) and _numbers(z["peak_position"], (2,)),
                 path, f"zones[{i}]: area, peak, mean and peak_position must be finite numbers")
        _require(isinstance(z.get("relations") or {}, dict), path, f"zones[{i}].relations must be a mapping")
        emb = z["embedding"]
        _require(isinstance(emb, list), path, f"zones[{i}].embedding must be a list of numbers")
        _require(len(emb) == enc["dim"], path, f"zones[{i}].embedding has {len(emb)} values, encoder dim is "
                                                f"{enc['dim']}")
        _require(all(is_finite_number(v) for v in emb), path,
                 f"zones[{i}].embedding has non-numeric or non-finite values")
        norm = math.sqrt(sum(v * v for v in emb))
        _require(abs(norm - 1.0) <= 1e-3, path, f"zones[{i}].embedding has norm {norm:.6g}; encoders write unit "
                                                 "vectors, so a scaled one would win every query")
        s = z["source"]
        _require(isinstance(s, dict) and {"estimate", "method"} <= set(s), path, f"zones[{i}].source is incomplete")
        est = s["estimate"]
        _require(isinstance(est, list) and len(est) in (2, 3)
                 and all(is_finite_number(v) for v in est),
                 path, f"zones[{i}].source.estimate must be 2 or 3 finite numbers (m), got {est!r:.80}")
        _require(all(0 <= v <= lim for v, lim in zip(est[:2], size[:2], strict=False)), path,
                 f"zones[{i}].source.estimate {est[:2]} lies outside the room {size[:2]} m")
        zones.append(ZoneNode(z["id"], z["gas"], z["cells"], z["area"], z["peak"], z["peak_position"], z["mean"],
                              z["description"], emb, SourceNode(s["estimate"], s["method"], s.get("corrected", False),
                                                                s.get("provenance", {}), s.get("raw"), s.get("gate"),
                                                                s.get("posterior")), z.get("relations") or {}))
    return OlfactoryGraph(data["environment"], enc, zones)
