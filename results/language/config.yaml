paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  grounding:
    _target_: smelldiff.graph.grounding.GroundingConfig
    encoder: minilm
    representation: ensemble
    aggregate: max
    correction: none
    nnn_k: 12
    nnn_alpha: 1.0
    qb_beta: 20.0
    lexical_weight: 0.3
    dense: true
    fuzzy_names: true
    decision: classifier
    classifier_c: 1.0
    classifier_balanced: true
    accept_threshold: 0.3033
    held_threshold: 0.2231
  filament:
    _target_: smelldiff.dispersion.filaments.FilamentConfig
    dt: 0.05
  _target_: smelldiff.eval.language.LanguageSuite
  encoders:
  - name: minilm
  - name: mpnet
  - name: clip
    pretrained: null
  corrections:
  - none
  - nnn
  - nnn_bank
  - qbnorm
  lexical_weights:
  - 0.0
  - 0.3
  - 0.5
  - 1.0
  classifier_cs:
  - 0.3
  - 1.0
  - 3.0
  - 10.0
  - 30.0
  classifier_balanced:
  - false
  - true
  folds: 5
  max_false_accept_rate: 0.05
  world: reference_room
  speed: 1.0
  sources:
    methane:
    - 7.0
    - 1.2
    - 0.5
    chlorine:
    - 2.0
    - 4.8
    - 0.5
    carbon_monoxide:
    - 3.6
    - 3.2
    - 0.5
  sweep:
    speed: 0.5
    sample_rate: 2.0
    spin_up: 60.0
    sensor: pid
  integrated: true
  seed: 0
  max_parameters_m: 50.0
seed: 0
out_dir: results/language
