paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  _target_: smelldiff.eval.language.LanguageSuite
  encoders:
  - name: minilm
  - name: clip
    pretrained: null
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
  filament:
    dt: 0.05
  nnn_k: 12
  nnn_alpha: 1.0
  seed: 0
seed: 0
out_dir: results/language
