# Our filament model against GADEN's own simulations (../shared/external/gaden/, see its README):
# python eval.py suite=gaden_agreement ['suite.cases=[PATH.npz, ...]']
# gamma and noise_std are fitted on fit_case alone (grid below); the other cases are reported with
# them fixed, each beside GADEN's own noise floor (smelldiff.eval.gaden_agreement).
defaults:
  - /mission@mission: default
  - /dispersion@filament: filament
  - _self_
_target_: smelldiff.eval.gaden_agreement.GadenAgreementSuite
cases:
  - ../shared/external/gaden/gaden_corridor_1.npz
  - ../shared/external/gaden/gaden_corridor_2.npz
fit_case: corridor_1
filament: {dt: 0.05}        # GADEN's wind reaches 1.6 m/s: dt x max|wind| <= 0.1 m; otherwise our defaults
fit:
  gamma: [2.5e-4, 5.0e-4, 1.0e-3, 2.0e-3, 4.0e-3]   # m^2/s (GADEN's shipped default 1e-3)
  noise_std: [0.005, 0.01, 0.02, 0.04]      # m per step and axis (ours 0.02)
averaging: {duration: 420.0, spin_up: 120.0, sample_every: 1.0}   # s; the corridor's transit takes under 100 s
seed: ${seed}
# Source localisation on GADEN's plumes: the mission's sweep and inference settings, GADEN's wind as
# the flow, the sensor at GADEN's layer and the candidate sources at heights above it.
lane_spacing: 0.5            # m
snapshot_period: 1.0         # s between GADEN's snapshots (not in the archive; a reading cycles over them)
heights_above_layer: [0.0, 0.2, 0.4]   # m
