# Paper Table "Language evaluation" (query sets: conf/language/queries.yaml).
_target_: smelldiff.eval.language.LanguageSuite
encoders:
  - {name: minilm}
  - {name: clip, pretrained: null}   # set a local open_clip checkpoint path to evaluate CLIP too
world: reference_room
speed: 1.0
sources:                              # the source_estimation scene
  methane: [7.0, 1.2, 0.5]
  chlorine: [2.0, 4.8, 0.5]
  carbon_monoxide: [3.6, 3.2, 0.5]
sweep: {speed: 0.5, sample_rate: 2.0, spin_up: 60.0, sensor: pid}
filament: {dt: 0.05}
nnn_k: 12
nnn_alpha: 1.0
seed: ${seed}
