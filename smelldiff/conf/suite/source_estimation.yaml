# Paper Table "Source-estimation error", the reference ethanol case and the species ablation.
# Sources were placed before any run: methane in the open lower-right flow, chlorine near the
# north wall upstream, carbon monoxide just upstream of the obstacle's front face (where the
# stagnation region should displace its peak), ethanol beside the obstacle's front corner.
defaults:
  - /flow@flow: builtin     # or: python eval.py suite=source_estimation flow@suite.flow=openfoam
  - /dispersion@filament: filament
  - _self_
_target_: smelldiff.eval.source_estimation.SourceEstimationSuite
world: reference_room
# flow: conf/flow/builtin.yaml at its default inlet, 1 m/s (+suite.flow.speed=0.5 for another)
sources:
  methane: [7.0, 1.2, 0.5]
  chlorine: [2.0, 4.8, 0.5]
  carbon_monoxide: [3.6, 3.2, 0.5]
reference: {gas: ethanol, source: [3.7, 2.7, 0.5]}
sweep:
  speed: 0.5                # m/s robot speed
  sample_rate: 2.0          # Hz
  spin_up: 60.0             # s before the robot starts
  sensor: pid
  noise_std: 0.0
filament:
  dt: 0.05                  # s; 1.0 m/s inlet peaks at 1.24 m/s, so dt <= 0.08 s
zones:
  sigma: 0.25               # m
  fraction: 0.3
  floor_ppm: 0.1
lane_spacing: 0.5           # m
seed: ${seed}
