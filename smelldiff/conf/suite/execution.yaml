# Paper Table "Matched Gazebo execution results", in MuJoCo: python eval.py suite=execution
# The arena (conf/world/arena.yaml), one leak per gas; the straight path from the spawn (2, 2) to
# each source is blocked by the arena's walls. Each gas is one mission (conf/mission/default.yaml
# with the arena's settings below), then ten spawn-noise runs per planner.
defaults:
  - /mission@mission: default
  - /planner@planners.astar: astar
  - /planner@planners.diffusion: diffusion
  - _self_
  - override /flow@mission.flow: potential
_target_: smelldiff.eval.execution.ExecutionSuite
mission:
  world: arena              # potential flow (0.5 m/s at the inlet): the wind turns around the arena's walls
  sweep: {speed: 1.0}       # m/s robot speed over the 24 m x 16 m arena
  filament: {obstacle_mode: slide}
  source_term: {lid: 1.2}   # the forward model's domain up to 1.2 m (the crates are 1 m tall)
  seed: ${seed}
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
runs: 10
video: true
