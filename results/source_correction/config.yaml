paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  study:
    _target_: smelldiff.correction.study.StudyConfig
    world: reference_room
    inlets:
    - 0.1
    - 0.5
    - 1.0
    spacing: 0.5
    margin: 0.3
    z: 0.5
    gas: ethanol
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
  _target_: smelldiff.eval.source_correction.SourceCorrectionSuite
  variants:
  - obstacle_mode: slide
  - physics: mean_field
  - flow: openfoam
  rooms:
  - study_twin_blocks
  - study_cross_flow
  - study_offset_vents
  rooms_spacing: 1.5
  library_offset: 0.25
  sweep_passes:
  - 2
  - 3
  local_look:
    radius: 0.8
    spacing: 0.2
    dwell: 3.0
  primary: sweep_smoothed
  study_dir: data/studies
  workers: 2
  progress: false
  release: false
seed: 0
out_dir: results/source_correction
