# Paper Table "Matched Gazebo execution results", in MuJoCo: python eval.py suite=execution
# The arena (conf/world/arena.yaml) in uniform wind, one leak per gas; the straight path from the
# spawn (2, 2) to each source is blocked by the arena's walls. Ten spawn-noise runs per gas and planner.
defaults:
  - /flow@flow: uniform
  - /planner@planners.astar: astar
  - /planner@planners.diffusion: diffusion
  - /dispersion@filament: filament
  - _self_
_target_: smelldiff.eval.execution.ExecutionSuite
world: arena
sources:                    # m; z = 0.5 m (the sensor height), methane 0.2 m (a floor-level pipe)
  chlorine: [19.5, 10.0, 0.5]
  ethanol: [14.0, 14.0, 0.5]
  methane: [21.0, 6.0, 0.2]
queries:
  chlorine: the swimming-pool smell
  ethanol: the alcohol smell
  methane: a natural gas leak
planners:
  astar: {name: "A*", snap: true}
  diffusion: {snap: true}
sweep: {speed: 1.0, sample_rate: 2.0, spin_up: 60.0}
filament: {obstacle_mode: slide}   # filaments slide along walls rather than piling up in uniform wind
lane_spacing: 0.5
follower: {}                # smelldiff.execution.follower.FollowerConfig (timeout 60 s, tolerance 0.30 m, ...)
runs: 10
video: true
seed: ${seed}
