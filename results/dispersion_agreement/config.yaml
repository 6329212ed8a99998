paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  _target_: smelldiff.eval.dispersion_agreement.DispersionAgreementSuite
  world: reference_room
  speed: 0.5
  gases:
  - ethanol
  - methane
  - chlorine
  sources:
  - - 2.0
    - 2.55
    - 0.5
  - - 6.5
    - 1.2
    - 0.5
  - - 3.0
    - 4.6
    - 0.5
  seed: 0
seed: 0
out_dir: results/dispersion_agreement
