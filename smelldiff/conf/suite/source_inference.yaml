# Source-term estimation on the reference room's geometry study (ours): python eval.py suite=source_inference
# The forward model comes from each inlet's solved flow, not from pre-simulated filament runs; the
# floor, the measured model error and the tempering are chosen on the study's training split.
defaults:
  - /study@study: reference_room
_target_: smelldiff.eval.source_inference.SourceInferenceSuite
study:
  seed: ${seed}
source_term: {}               # SourceTermConfig fields that differ from the deployed defaults
floors: [0.2, 0.35, 0.5]      # detection floors tried (fractions of the largest reading)
temperatures: [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10]   # tempering T of the sigma = 1 log-likelihood
study_dir: ${paths.data_dir}/studies
workers: 2
progress: true
