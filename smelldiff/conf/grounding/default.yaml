# How requests are grounded (smelldiff.graph.grounding.GroundingConfig; the one place for these
# defaults). Chosen on the development split of conf/language/requests.yaml by
# `python eval.py suite=language` (results/language/selection.md); accept_threshold is that
# suite's calibration on the same split.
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
accept_threshold: 0.3846
