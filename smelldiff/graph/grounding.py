"""Grounding a request to a catalogue gas: symbolic names first, then dense (and lexical) scores
with a hubness correction, then a calibrated acceptance threshold.

Order of decisions for one request (:meth:`Grounder.ground`):

1. Symbolic: a request that names catalogue gases (name, display name, formula, synonym; tokens of
   five or more letters also within a Damerau-Levenshtein distance of 1, or 2 from eight letters,
   so "metane" and "amonnia" count) is answered from the vocabulary, exactly.
2. Otherwise every catalogue gas and ``air`` is scored. Dense: cosine between the request and each
   candidate's texts (``bare``: the name; ``enriched``: the description; ``ensemble``: the
   description, the names and the cue phrases of conf/gas, reduced by ``max`` or ``mean``), minus a
   per-candidate hubness bias: NNN (Chowdhury et al. 2024: alpha times the mean of the top-k
   similarities of gas-free reference probes) with the paper's 12 probes or the larger probe bank,
   or querybank normalisation (the inverted-softmax form of QB-Norm, Bogolin et al. 2022, over the
   probe bank). Lexical: BM25 over each candidate's names, description and cues, scaled by the
   request's best BM25 score, added with ``lexical_weight`` (0: dense only).
3. Acceptance, by ``decision``. ``margin``: the winner is accepted when it is a gas and its score
   beats air's by ``accept_threshold``. ``classifier``: the open-set decision of
   :mod:`smelldiff.graph.open_set` gives probabilities of the 8 gases, air and ``none`` (outside
   the catalogue); the most probable class wins, and a gas is accepted when its probability is at
   least ``accept_threshold``. ``verifier``: the scores rank as with ``margin`` and the open-set
   decision verifies their winner (accepted when none is not more probable and the winner's
   probability is at least ``accept_threshold``). Each threshold is calibrated on the development
   split. Otherwise
   the answer is "no confident match" with the top candidates, "outside the catalogue", or "no
   gas" when air wins.
4. Within a graph (:meth:`Grounder.within`): when the catalogue-wide answer is not a gas the graph
   holds, the gases it does hold are ranked by the same scores, and the first is accepted when
   the open-set decision gives it at least ``held_threshold`` and ``none`` is not more probable.
   Asking for something in the room is the usual case, and a room holds one to three of the eight
   gases, so a gas that is second over the catalogue can be first in the room; the threshold is
   calibrated (development split) against requests for air, for things outside the catalogue and
   for gases the room lacks.
"""

from __future__ import annotations

import re
from collections.abc import Collection
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
from rapidfuzz.distance import DamerauLevenshtein

from smelldiff.config_files import build_entry, config_entry
from smelldiff.dispersion.gases import gas_catalogue
from smelldiff.graph.encoders import TextEncoder
from smelldiff.graph.request_set import NONE

AIR = "air"
REPRESENTATIONS = ("bare", "enriched", "ensemble")
CORRECTIONS = ("none", "nnn", "nnn_bank", "qbnorm")
DECISIONS = ("margin", "classifier", "verifier")
STOPWORDS = frozenset("a an the and or of in on at to from for with by is it its this that there here my our "
                      "your near next up down out off all some any no not be was were are has have had".split())


@lru_cache(maxsize=1)
def language_config() -> dict:
    """conf/language/probes.yaml and queries.yaml merged."""
    return {k: v for name in ("probes", "queries") for k, v in config_entry("language", name).items()}


def candidate_texts(representation: str) -> dict[str, list[str]]:
    """Candidate name -> its texts, for the 8 catalogue gases plus air."""
    air = language_config()["air"]
    if representation == "bare":
        out = {name: [gas.display_name] for name, gas in gas_catalogue().items()}
        out[AIR] = [air["name"]]
    elif representation == "enriched":
        out = {name: [gas.description] for name, gas in gas_catalogue().items()}
        out[AIR] = [air["description"]]
    elif representation == "ensemble":
        out = {name: [gas.description, ", ".join(dict.fromkeys([gas.display_name, *gas.synonyms])), *gas.cues]
               for name, gas in gas_catalogue().items()}
        out[AIR] = [air["description"], *air["cues"]]
    else:
        raise ValueError(f"representation must be one of {REPRESENTATIONS}, got {representation!r}")
    return out


def _words(text: str) -> list[str]:
    return re.findall(r"[a-z0-9]+", text.lower())


# ---- symbolic names ----------------------------------------------------------------------------

@lru_cache(maxsize=1)
def _vocabulary() -> tuple[list[tuple[tuple[str, ...], str]], list[tuple[str, str]]]:
    """(word-sequence terms, case-sensitive short formulas), longest terms first."""
    terms, formulas = [], []
    for name, gas in gas_catalogue().items():
        for term in {name.replace("_", " "), gas.display_name, gas.formula, *gas.synonyms}:
            if len(term) <= 3 and any(c.isupper() for c in term):
                formulas.append((term, name))  # "He", "CO": case matters ("he", "co-worker")
            elif _words(term):
                terms.append((tuple(_words(term)), name))
    return sorted(terms, key=lambda x: -len(" ".join(x[0]))), formulas


def _close(word: str, target: str) -> bool:
    if word == target:
        return True
    if min(len(word), len(target)) < 5:
        return False
    return DamerauLevenshtein.distance(word, target) <= (2 if len(target) >= 8 else 1)


def named_gases(text: str, fuzzy: bool = True) -> list[str]:
    """Catalogue gases that ``text`` names (name, display name, formula or synonym), in order of
    first mention; with ``fuzzy`` a word of five or more letters may be misspelled."""
    terms, formulas = _vocabulary()
    words = _words(text)
    used = [False] * len(words)
    found: list[tuple[int, str]] = []
    for term, gas in terms:
        n = len(term)
        for i in range(len(words) - n + 1):
            if any(used[i:i + n]):
                continue
            if all((_close(w, t) if fuzzy else w == t) for w, t in zip(words[i:i + n], term, strict=True)):
                used[i:i + n] = [True] * n
                found.append((i, gas))
    for formula, gas in formulas:
        for m in re.finditer(rf"(?<![A-Za-z0-9]){re.escape(formula)}(?![A-Za-z0-9])", text):
            found.append((len(re.findall(r"[A-Za-z0-9]+", text[:m.start()])), gas))
    out = []
    for _, gas in sorted(found):
        if gas not in out:
            out.append(gas)
    return out


# ---- scoring -----------------------------------------------------------------------------------

@dataclass
class GroundingConfig:
    """How requests are scored and accepted (conf/grounding/; defaults chosen on the development split).

    encoder: the default encoder's name (conf/encoder/);
    representation: bare | enriched | ensemble; aggregate: max | mean over a candidate's texts;
    correction: none | nnn (the paper's 12 reference probes) | nnn_bank (the probe bank) | qbnorm;
    nnn_k, nnn_alpha: NNN's top-k and weight; qb_beta: inverse temperature of qbnorm;
    lexical_weight: weight of the scaled BM25 score (0: dense only); dense: False scores by BM25
    alone (the lexical baseline); fuzzy_names: misspelled names count as named;
    decision: margin | classifier | verifier (the module docstring); classifier_c: the classifier's
    inverse regularisation; classifier_balanced: its classes weighed by the inverse of their counts;
    accept_threshold: the winner's margin over air (``margin``) or its
    probability (``classifier``, ``verifier``) needed to accept it; held_threshold: the probability
    a graph's best-ranked gas needs to be accepted within the graph (:meth:`Grounder.within`;
    None: the catalogue-wide answer only; unused with ``margin``).
    """

    encoder: str
    representation: str
    aggregate: str
    correction: str
    nnn_k: int
    nnn_alpha: float
    qb_beta: float
    lexical_weight: float
    dense: bool
    fuzzy_names: bool
    decision: str
    classifier_c: float
    classifier_balanced: bool
    accept_threshold: float
    held_threshold: float | None

    def __post_init__(self):
        if self.decision not in DECISIONS:
            raise ValueError(f"grounding.decision must be one of {DECISIONS}, got {self.decision!r}")
        if self.decision != "margin" and not (self.classifier_c > 0 and 0 <= self.accept_threshold <= 1):
            raise ValueError(f"grounding with decision: {self.decision} needs classifier_c > 0 and accept_threshold (a "
                             f"probability) in [0, 1], got {self.classifier_c!r} and {self.accept_threshold!r}")
        if self.held_threshold is not None and not 0 <= self.held_threshold <= 1:
            raise ValueError(f"grounding.held_threshold must be null or a probability in [0, 1] (unused with "
                             f"decision: margin, which has no probabilities), got {self.held_threshold!r}")
        if self.representation not in REPRESENTATIONS:
            raise ValueError(f"grounding.representation must be one of {REPRESENTATIONS}, got {self.representation!r}")
        if self.aggregate not in ("max", "mean"):
            raise ValueError(f"grounding.aggregate must be 'max' or 'mean', got {self.aggregate!r}")
        if self.correction not in CORRECTIONS:
            raise ValueError(f"grounding.correction must be one of {CORRECTIONS}, got {self.correction!r}")
        if self.nnn_k < 1 or self.qb_beta <= 0 or self.lexical_weight < 0:
            raise ValueError("grounding needs nnn_k >= 1, qb_beta > 0 and lexical_weight >= 0, got "
                             f"{self.nnn_k}, {self.qb_beta}, {self.lexical_weight}")
        if not self.dense and self.lexical_weight <= 0:
            raise ValueError("grounding with dense: false needs lexical_weight > 0 (nothing would score)")


def default_grounder(name: str = "default", **encoder_kwargs) -> Grounder:
    """The grounder of conf/grounding/<name>.yaml with its encoder built (kwargs go to the encoder)."""
    from smelldiff.graph.encoders import build_encoder

    config = grounding_config(name)
    return Grounder(build_encoder(config.encoder, **encoder_kwargs), config)


def grounding_config(name: str = "default", **overrides) -> GroundingConfig:
    """conf/grounding/<name>.yaml as a GroundingConfig, with ``overrides`` applied."""
    return build_entry("grounding", name, overrides)


@dataclass
class Grounding:
    """One request's answer over the catalogue: ``gas`` (a gas, ``air``, or None for no confident
    match), whether it was ``named``, ``accepted``, the ``margin`` over air (raw scores), the
    ``ranking`` [(candidate, score)] best first (scores, or probabilities with decision:
    classifier), a ``reason``, and with the classifier the probability that it is ``outside``,
    of the winner, and of every class (``probabilities``, the candidates and ``none``)."""

    query: str
    gas: str | None
    named: list[str]
    accepted: bool
    margin: float | None
    ranking: list[tuple[str, float]] = field(default_factory=list)
    reason: str = ""
    outside: float | None = None  # the open-set decision's probability of ``none`` (classifier, verifier)
    probability: float | None = None  # and of the winner
    probabilities: dict[str, float] | None = None

    def top(self, k: int) -> list[str]:
        return [g for g, _ in self.ranking[:k]]


class Grounder:
    """Scores requests against the catalogue's gases plus air (see the module docstring)."""

    def __init__(self, encoder: TextEncoder, config: GroundingConfig | None = None, holdout: Collection[str] = ()):
        """``holdout``: development requests the classifier must not train on (cross-validation)."""
        self.encoder = encoder
        self.config = config or grounding_config()
        texts = candidate_texts(self.config.representation)
        self.names = list(texts)
        counts = np.array([len(texts[n]) for n in self.names])
        self.starts = np.concatenate([[0], np.cumsum(counts)[:-1]])  # each candidate's texts are contiguous
        self.counts = counts
        self.text_matrix = encoder.encode([t for n in self.names for t in texts[n]])  # (T, d)
        self.bias = self._bias() if self.config.dense else np.zeros(len(self.names))
        self.bm25 = self._bm25() if self.config.lexical_weight > 0 else None
        self.classifier = None
        if self.config.decision != "margin":
            from smelldiff.graph.open_set import fit_open_set

            self.classifier = fit_open_set(self.features, candidate_texts("ensemble"), language_config()["outside"],
                                           self.config.classifier_c, holdout, self.config.classifier_balanced)

    def features(self, queries: list[str], scores: np.ndarray | None = None) -> np.ndarray:
        """(Q, dim + C) the open-set classifier's input: the embedding and the candidate scores
        (``scores``, from :meth:`scores`, when already computed)."""
        scores = self.scores(queries) if scores is None else scores
        return np.hstack([self.encoder.encode(queries).astype(np.float64), scores])

    def with_threshold(self, accept_threshold: float) -> Grounder:
        """The same grounder (shared embeddings) with another acceptance threshold."""
        return self.with_settings(accept_threshold=float(accept_threshold))

    def with_settings(self, **changes) -> Grounder:
        """The same fitted grounder (embeddings, classifier) with settings that only the decision
        reads changed (``accept_threshold``, ``held_threshold``)."""
        import copy

        out = copy.copy(self)
        out.config = replace(self.config, **changes)
        return out

    def _dense(self, emb: np.ndarray) -> np.ndarray:
        """(Q, C) cosine of each row of ``emb`` with each candidate, reduced over its texts."""
        sims = (emb @ self.text_matrix.T).astype(np.float64)  # (Q, T)
        if self.config.aggregate == "max":
            return np.maximum.reduceat(sims, self.starts, axis=1)
        return np.add.reduceat(sims, self.starts, axis=1) / self.counts

    def _bias(self) -> np.ndarray:
        cfg = self.config
        if cfg.correction == "none":
            return np.zeros(len(self.names))
        probes = language_config()["reference_probes" if cfg.correction == "nnn" else "probe_bank"]
        sims = self._dense(self.encoder.encode(probes))  # (R, C)
        if cfg.correction == "qbnorm":
            from scipy.special import logsumexp

            return logsumexp(cfg.qb_beta * sims, axis=0) / cfg.qb_beta
        k = min(cfg.nnn_k, len(probes))
        return cfg.nnn_alpha * np.sort(sims, axis=0)[-k:].mean(axis=0)

    def _bm25(self):
        from rank_bm25 import BM25Okapi

        docs = candidate_texts("ensemble")
        return BM25Okapi([_tokens(" ".join(docs[n])) for n in self.names])

    def scores(self, queries: list[str]) -> np.ndarray:
        """(Q, C) scores over ``self.names``: corrected dense plus weighted, scaled BM25."""
        if self.config.dense:
            out = self._dense(self.encoder.encode(queries)) - self.bias[None, :]
        else:
            out = np.zeros((len(queries), len(self.names)))
        if self.bm25 is not None:
            for i, q in enumerate(queries):
                lex = np.asarray(self.bm25.get_scores(_tokens(q)), dtype=np.float64)
                if lex.max() > 0:
                    out[i] += self.config.lexical_weight * lex / lex.max()
        return out

    def decision_scores(self, queries: list[str]) -> np.ndarray:
        """What the decision reads: (Q, C) the scores (``margin``), (Q, C + 1) the class
        probabilities of the candidates and ``none`` (``classifier``), or both side by side, (Q,
        2 C + 1) (``verifier``). The first C columns rank."""
        scores = self.scores(queries)
        if self.classifier is None:
            return scores
        probs = self.classifier.probabilities(self.features(queries, scores))
        return np.hstack([scores, probs]) if self.config.decision == "verifier" else probs

    def ground_many(self, queries: list[str], scores: np.ndarray | None = None) -> list[Grounding]:
        """Answers for ``queries``; ``scores`` (from :meth:`decision_scores`) saves recomputing them
        when only the acceptance threshold differs."""
        score = self.decision_scores(queries) if scores is None else scores
        air = self.names.index(AIR)
        out = []
        for q, full in zip(queries, score, strict=True):
            row = full[:len(self.names)]
            order = np.argsort(-row, kind="stable")
            ranking = [(self.names[i], float(row[i])) for i in order]
            named = named_gases(q, self.config.fuzzy_names)
            if named:
                ranking = [r for r in ranking if r[0] in named] + [r for r in ranking if r[0] not in named]
                out.append(Grounding(q, ranking[0][0], named, True, None, ranking,
                                     f"the request names {', '.join(named)}"))
                continue
            best = ranking[0][0]
            gas_best = next(r for r in ranking if r[0] != AIR)
            margin = float(gas_best[1] - row[air])
            if self.classifier is not None:
                probs = full[-(len(self.names) + 1):]
                answer = self._classified(q, ranking, margin, float(probs[self.names.index(best)]), float(probs[-1]))
                answer.probabilities = dict(zip([*self.names, NONE], map(float, probs), strict=True))
                out.append(answer)
            elif best == AIR:
                out.append(Grounding(q, AIR, [], False, margin, ranking, "the no-gas (air) candidate scores highest"))
            elif margin < self.config.accept_threshold:
                top = ", ".join(f"{g} {s:.3f}" for g, s in ranking[:3])
                out.append(Grounding(q, None, [], False, margin, ranking,
                                     f"no confident match (margin over air {margin:.3f} < "
                                     f"{self.config.accept_threshold:.3f}); top candidates: {top}"))
            else:
                out.append(Grounding(q, best, [], True, margin, ranking, "highest score"))
        return out

    def _classified(self, query: str, ranking: list[tuple[str, float]], margin: float, p: float,
                    outside: float) -> Grounding:
        """The open-set decision's answer for the ranked winner, whose probability is ``p``."""
        best = ranking[0][0]
        top = ", ".join(f"{g} {s:.2f}" for g, s in ranking[:3])
        if outside > p:
            return Grounding(query, None, [], False, margin, ranking,
                             f"outside the catalogue (P(none) {outside:.2f}); top candidates: {top}", outside, p)
        if best == AIR:
            return Grounding(query, AIR, [], False, margin, ranking, "the no-gas (air) class ranks first",
                             outside, p)
        if p < self.config.accept_threshold:
            return Grounding(query, None, [], False, margin, ranking,
                             f"no confident match (P({best}) {p:.2f} < {self.config.accept_threshold:.2f}); "
                             f"top candidates: {top}, none {outside:.2f}", outside, p)
        return Grounding(query, best, [], True, margin, ranking, f"ranked first, P {p:.2f}", outside, p)

    def ground(self, query: str) -> Grounding:
        return self.ground_many([query])[0]

    def within(self, answer: Grounding, held: Collection[str]) -> Grounding | None:
        """The answer restricted to the gases ``held`` (a graph's zones; item 4 of the module
        docstring), or None where it does not apply: a named request, no open-set decision, no
        ``held_threshold``, or nothing held."""
        t = self.config.held_threshold
        ranked = [(g, s) for g, s in answer.ranking if g in held and g != AIR]
        if answer.named or answer.probabilities is None or t is None or not ranked:
            return None
        best = ranked[0][0]
        p, outside = answer.probabilities[best], answer.probabilities[NONE]
        if p >= t and outside <= p:
            return Grounding(answer.query, best, [], True, answer.margin, ranked,
                             f"ranked first of the graph's gases ({', '.join(g for g, _ in ranked)}), P {p:.2f}",
                             outside, p, answer.probabilities)
        return Grounding(answer.query, None, [], False, answer.margin, ranked,
                         f"no confident match among the graph's gases (P({best}) {p:.2f}, held_threshold "
                         f"{t:.2f}, none {outside:.2f})", outside, p, answer.probabilities)


def _tokens(text: str) -> list[str]:
    """Lower-case words without stop words, with a trailing plural 's' removed (BM25 tokens)."""
    return [w[:-1] if len(w) > 3 and w.endswith("s") and not w.endswith("ss") else w
            for w in _words(text) if w not in STOPWORDS]
