# The paper's grounding: enriched descriptions, NNN with its 12 reference probes, no lexical term,
# no fuzzy names, acceptance when the winner beats air.
_target_: smelldiff.graph.grounding.GroundingConfig
encoder: minilm       # conf/encoder/ (the graph's zones are embedded with it)
representation: enriched
aggregate: max
correction: nnn
nnn_k: 12
nnn_alpha: 1.0
qb_beta: 20.0
lexical_weight: 0.0
dense: true
fuzzy_names: false
decision: margin
classifier_c: 1.0      # unused with decision: margin
classifier_balanced: false
accept_threshold: 0.0
held_threshold: null     # no decision within a graph (the paper grounds over the catalogue)
