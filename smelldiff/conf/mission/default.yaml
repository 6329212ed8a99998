# The mission as deployed (smelldiff.mission.mission.Mission): python -m smelldiff mission ... or
# smelldiff mission --world W --leak GAS X Y [Z] --request TEXT. Fields and their meaning are
# documented in that class and the dataclasses it builds (SweepConfig, ZoneConfig, LocaliseConfig,
# SourceTermConfig, SecondLook, FollowerConfig); set only what a run changes.
defaults:
  - /flow@flow: builtin
  - /planner@planner: astar
  - /dispersion@filament: filament
  - _self_
_target_: smelldiff.mission.mission.Mission
world: reference_room
planner: {snap: true}
sweep: {speed: 0.5, sample_rate: 2.0, spin_up: 60.0}
zones: {}
localise: {estimator: source_term, search_radius: 1.5}
source_term: {}
second_look: {when: 0.3, radius: 0.8, spacing: 0.2, dwell: 3.0}
follower: {tolerance: 0.1}   # m: the robot stops within 0.1 m of the goal (paper: 0.30 m)
