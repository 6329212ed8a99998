paths:
  data_dir: data
  output_dir: outputs
  results_dir: results
suite:
  _target_: smelldiff.eval.flow_crosscheck.FlowCrossCheckSuite
  world: reference_room
  speeds:
  - 0.1
  - 0.5
  - 1.0
  builtin: {}
  openfoam: {}
seed: 0
out_dir: results/flow_crosscheck
