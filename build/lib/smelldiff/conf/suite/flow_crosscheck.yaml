# Built-in flow solver vs OpenFOAM (needs Debian's openfoam package).
_target_: smelldiff.eval.flow_crosscheck.FlowCrossCheckSuite
world: reference_room
speeds: [0.1, 0.5, 1.0]   # m/s, the paper's inlet settings
builtin: {}               # overrides of conf/flow/builtin.yaml fields
openfoam: {}              # overrides of conf/flow/openfoam.yaml fields
