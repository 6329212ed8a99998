# How requests are grounded (smelldiff.graph.grounding.GroundingConfig; the one place for these
# defaults). Chosen on the development split of conf/language/requests.yaml by
# `python eval.py suite=language` (results/language/selection.md); accept_threshold is that
# suite's calibration on the same split (out of sample: 5-fold cross-validation), accepting at most
# 5 % of its air and outside requests.
_target_: smelldiff.graph.grounding.GroundingConfig
encoder: minilm       # conf/encoder/ (the graph's zones are embedded with it)
representation: ensemble
aggregate: max
correction: none
nnn_k: 12
nnn_alpha: 1.0
qb_beta: 20.0
lexical_weight: 0.3
dense: true
fuzzy_names: true
decision: classifier  # the open-set decision (smelldiff.graph.open_set) ranks and decides
classifier_c: 1.0
classifier_balanced: true   # classes weighed by the inverse of their example counts
accept_threshold: 0.3033  # the winner's probability needed to accept it
held_threshold: 0.2231  # within a graph: its best-ranked gas's probability needed (in_graph.md)
