paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  study:
    _target_: smelldiff.eval.correction.study.StudyConfig
    world: reference_room
    inlets:
    - 0.1
    - 0.5
    - 1.0
    spacing: 0.5
    margin: 0.3
    z: 0.5
    gas: chlorine
    physics: filament
    obstacle_mode: gaden
    dt: 0.05
    averaging:
      duration: 180.0
      spin_up: 60.0
      sample_every: 1.0
    sweep:
      speed: 0.5
      sample_rate: 2.0
      spin_up: 60.0
      sensor: pid
    lane_spacing: 0.5
    local_look: null
    smoothing_sigma: 0.25
    flow: {}
    seed: 0
    lattice_offset: 0.0
    maps: false
  _target_: smelldiff.eval.source_inference.SourceInferenceSuite
  source_term: {}
  floors:
  - 0.5
  temperatures:
  - 0.005
  - 0.01
  - 0.02
  - 0.05
  - 0.1
  - 0.2
  - 0.5
  - 1
  - 2
  - 5
  - 10
  study_dir: data/studies
  workers: 2
  progress: true
seed: 0
out_dir: results/source_inference_chlorine
