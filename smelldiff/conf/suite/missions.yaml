# Randomised missions (ours; the paper's execution table widened): python eval.py suite=missions
# Each mission: a room family in turn, an inlet speed, 1-3 leaks at random free positions, a request
# drawn from the language test split for the first leak's gas; the deployed mission against the
# smoothed sweep peak and the true leak, each goal planned with A* and diffusion and followed in
# MuJoCo. suite.splits=[development] for the split settings are chosen on.
defaults:
  - /mission@mission: default
  - /planner@planners.astar: astar
  - /planner@planners.diffusion: diffusion
  - _self_
_target_: smelldiff.eval.missions.MissionsSuite
mission:
  seed: ${seed}
  localise: {threads: 1}   # the two worker processes below share the two cores
planners:
  astar: {name: "A*", snap: true}
  diffusion: {snap: true}
families:
  - {name: reference_room, world: reference_room, flow: builtin}
  - {name: study_twin_blocks, world: study_twin_blocks, flow: builtin}
  - {name: study_cross_flow, world: study_cross_flow, flow: builtin}
  - {name: study_offset_vents, world: study_offset_vents, flow: builtin}
  - {name: arena, world: arena, flow: potential, sweep_speed: 1.0, lid: 1.2}
  - {name: procedural, procedural: scattered, flow: potential}
count: 155                 # missions drawn: 101 in the test split, 54 in the development split
dev_percent: 30
splits: [test]
speeds: [0.1, 1.0]         # m/s, on a 0.05 m/s lattice
gases: [methane, chlorine, ethanol, carbon_monoxide, ammonia, hydrogen_sulfide, helium, gasoline_vapor]
leak_spacing: 1.0          # m between leaks
spawn_distance: 2.0        # m from the spawn to the requested leak
success_radius: 0.5        # m
workers: 2
progress: true
seed: ${seed}
