# The geometry study and the paper's correction analysis (Section "Obstacle-Aware Source
# Estimation"): python eval.py suite=source_correction [suite.workers=2]
# Study settings: conf/study/reference_room.yaml; override any, e.g. suite.study.inlets='[1.0]'
# suite.study.spacing=1.0 for a quick run. Records are kept under study_dir and reused, so an
# interrupted run resumes.
defaults:
  - /study@study: reference_room
_target_: smelldiff.eval.source_correction.SourceCorrectionSuite
study:
  seed: ${seed}
variants:                 # the physics table: same positions and inlets
  - {obstacle_mode: slide}
  - {physics: mean_field}
  - {flow: openfoam}       # the paper's kind of CFD (simpleFoam, conf/flow/openfoam.yaml)
rooms: [study_twin_blocks, study_cross_flow, study_offset_vents]   # paper: three more solved rooms
rooms_spacing: 1.5        # m, a coarser lattice there
library_offset: 0.25       # m: whole-map matching against the training maps plus a study on the lattice
                          # shifted by this much (the positions between the main lattice's); null: off
sweep_passes: [2, 3]      # more evidence per case: tables whose sweeps run the path back and forth this
                          # many times (one more main study each, same positions and seeds); []: none
local_look:               # tables whose robot, after one pass, dwells at stations around the sweep's smoothed
  radius: 0.8             # m    peak (smelldiff.sensing.local_look; one more main study; the observed peak
  spacing: 0.2            # m    stays the sweep's); null: none
  dwell: 3.0              # s
primary: sweep_smoothed   # observed peak of the main table: the sweep map's smoothed peak
study_dir: ${paths.data_dir}/studies
workers: 2
progress: true
release: false            # true: write the correction model the pipeline uses (smelldiff/checkpoints/correction/)
