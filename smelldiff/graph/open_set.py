"""The open-set decision of grounding: which of the 8 gases, clean air, or none of them.

A margin over air cannot tell a gas request from a smell the catalogue lacks: "the pizza oven"
scores high for methane (an oven is in its cues) and low for air, so it is accepted. This module
adds an explicit outside hypothesis (``none``) and learns the decision: a multinomial logistic
regression over the request's embedding (the grounder's encoder, ``dim`` values) and the
grounder's zero-shot scores of the 9 candidates, with the classes 8 gases, ``air`` and ``none``.

Its training examples are the candidates' own texts (each gas's description, names and cues; air's
description and cues), the outside texts of conf/language/probes.yaml, and the development split
of conf/language/requests.yaml (never the test split). The suite scores the development split by
cross-validation (``holdout``: requests left out of training), so its numbers there are
out-of-sample too.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from dataclasses import dataclass

import numpy as np
from sklearn.linear_model import LogisticRegression

from smelldiff.graph.request_set import NONE, requests

FeatureFn = Callable[[list[str]], np.ndarray]


def training_examples(candidate_texts: dict[str, list[str]], outside_texts: list[str],
                      holdout: Collection[str] = ()) -> tuple[list[str], list[str]]:
    """(texts, labels): the candidates' texts, the outside texts (label ``none``) and the
    development requests not in ``holdout``."""
    texts, labels = [], []
    for name, items in candidate_texts.items():
        texts += items
        labels += [name] * len(items)
    texts += outside_texts
    labels += [NONE] * len(outside_texts)
    held = set(holdout)
    for r in requests("development"):
        if r.query not in held:
            texts.append(r.query)
            labels.append(r.gas)
    return texts, labels


@dataclass(frozen=True)
class OpenSetClassifier:
    """A fitted decision: ``classes`` (candidates then ``none``) and the regression over features."""

    classes: tuple[str, ...]
    model: LogisticRegression

    def probabilities(self, features: np.ndarray) -> np.ndarray:
        """(Q, K) class probabilities, columns in ``self.classes`` order, for (Q, F) features."""
        p = self.model.predict_proba(features)
        order = [list(self.model.classes_).index(c) for c in self.classes]
        return p[:, order]


def fit_open_set(features: FeatureFn, candidate_texts: dict[str, list[str]], outside_texts: list[str],
                 c: float, holdout: Collection[str] = (), balanced: bool = False) -> OpenSetClassifier:
    """Fit the decision with inverse regularisation ``c`` (scikit-learn's C; lbfgs, deterministic);
    ``balanced`` weighs each class by the inverse of its share of the examples (``none`` has about
    three times as many as a gas), so that no class wins by its count alone.

    features: texts -> (N, F) feature rows (the grounder's embedding and candidate scores)."""
    if not c > 0:
        raise ValueError(f"grounding.classifier_c must be > 0, got {c!r}")
    texts, labels = training_examples(candidate_texts, outside_texts, holdout)
    classes = (*candidate_texts, NONE)
    missing = set(classes) - set(labels)
    if missing:
        raise ValueError(f"the open-set decision has no training example of {sorted(missing)}")
    model = LogisticRegression(C=c, max_iter=5000, class_weight="balanced" if balanced else None)
    model.fit(features(texts), np.array(labels))
    return OpenSetClassifier(classes, model)
