"""Grounding a request to a gas: cosine scores, Nearest Neighbor Normalization, the air-contrastive
acceptance threshold, and the symbolic absent-gas check.

NNN (Chowdhury et al. 2024): S(q, z) = q.z - alpha * mean of the top-k similarities r.z over a
fixed set of gas-free reference probes r; the subtracted term depends on the candidate z, so it
can change the winner (hubness correction). The air-contrastive score s(q, z) - s(q, air) only
decides acceptance: it subtracts the same number from every candidate and never changes ranking.
The absent-gas check is symbolic: a request that names a catalogue gas (name or synonym) is
answered from the vocabulary, `absent` when the graph holds no such gas.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import yaml

from smelldiff.dispersion.gases import gas_catalogue
from smelldiff.graph.encoders import TextEncoder
from smelldiff.world.room import world_dir

AIR = "air"


@lru_cache(maxsize=1)
def language_config() -> dict:
    """conf/language/probes.yaml and queries.yaml merged."""
    folder = world_dir().parent / "language"
    out = {}
    for name in ("probes", "queries"):
        out.update(yaml.safe_load((folder / f"{name}.yaml").read_text()))
    return out


def candidate_texts(representation: str) -> dict[str, str]:
    """Candidate name -> text for the 8 catalogue gases plus air (``bare`` or ``enriched``)."""
    cfg = language_config()["air"]
    if representation == "bare":
        out = {name: gas.display_name for name, gas in gas_catalogue().items()}
        out[AIR] = cfg["name"]
    elif representation == "enriched":
        out = {name: gas.description for name, gas in gas_catalogue().items()}
        out[AIR] = cfg["description"]
    else:
        raise ValueError(f"representation must be 'bare' or 'enriched', got {representation!r}")
    return out


def _normalise(text: str) -> str:
    return " " + re.sub(r"[^a-z0-9]+", " ", text.lower()).strip() + " "


@lru_cache(maxsize=1)
def _vocabulary() -> list[tuple[str, str]]:
    terms = []
    for name, gas in gas_catalogue().items():
        for term in {name.replace("_", " "), gas.display_name, gas.formula, *gas.synonyms}:
            t = _normalise(term)
            if t.strip():
                terms.append((t, name))
    return sorted(terms, key=lambda x: -len(x[0]))  # longest first


def named_gases(text: str) -> list[str]:
    """Catalogue gases that ``text`` names explicitly (name, display name, formula or synonym)."""
    t = _normalise(text)
    found = []
    for term, gas in _vocabulary():
        if term in t:
            t = t.replace(term, " ")
            if gas not in found:
                found.append(gas)
    return found


@dataclass
class Scorer:
    """Scores queries against named candidate embeddings, optionally with NNN.

    Parameters
    ----------
    encoder
        Text encoder.
    candidates
        Candidate name -> embedding (dim,) (unit norm).
    nnn, nnn_k, nnn_alpha
        Nearest Neighbor Normalization with the committed reference probes.
    """

    encoder: TextEncoder
    candidates: dict[str, np.ndarray]
    nnn: bool = True
    nnn_k: int = 12
    nnn_alpha: float = 1.0

    def __post_init__(self):
        self.names = list(self.candidates)
        self.matrix = np.stack([self.candidates[n] for n in self.names])  # (C, d)
        probes = self.encoder.encode(language_config()["reference_probes"])
        sims = probes @ self.matrix.T  # (R, C)
        k = min(self.nnn_k, len(probes))
        self.bias = self.nnn_alpha * np.sort(sims, axis=0)[-k:].mean(axis=0) if self.nnn else np.zeros(len(self.names))

    def scores(self, queries: list[str]) -> np.ndarray:
        """(Q, C) scores: cosine minus the NNN bias of each candidate."""
        return self.encoder.encode(queries) @ self.matrix.T - self.bias[None, :]

    def rank(self, queries: list[str]) -> list[list[tuple[str, float]]]:
        out = []
        for row in self.scores(queries):
            order = np.argsort(-row, kind="stable")
            out.append([(self.names[i], float(row[i])) for i in order])
        return out


def probe_scorer(encoder: TextEncoder, representation: str = "enriched", nnn: bool = True, nnn_k: int = 12,
                 nnn_alpha: float = 1.0) -> Scorer:
    """Scorer over the catalogue's 8 gases plus air."""
    texts = candidate_texts(representation)
    emb = encoder.encode(list(texts.values()))
    return Scorer(encoder, dict(zip(texts, emb, strict=True)), nnn, nnn_k, nnn_alpha)
