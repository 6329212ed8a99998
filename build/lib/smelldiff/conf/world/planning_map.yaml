# The 10 m x 6 m planner-comparison map (paper, Section "Protocol"): staggered walls and crates
# so that most start-goal pairs 3 m apart have no straight route.
name: planning_map
size: [10.0, 6.0, 3.0]
resolution: 0.1
obstacles:
  - {min: [2.0, 1.2, 0.0], max: [2.6, 4.2, 1.5]}
  - {min: [4.2, 0.0, 0.0], max: [4.8, 2.2, 1.5]}
  - {min: [4.2, 3.6, 0.0], max: [4.8, 6.0, 1.5]}
  - {min: [6.6, 1.6, 0.0], max: [7.8, 2.4, 1.5]}
  - {min: [6.8, 3.8, 0.0], max: [7.4, 5.0, 1.5]}
  - {min: [8.6, 0.8, 0.0], max: [9.2, 1.6, 1.5]}
inlets:
  - {wall: west, span: [1.0, 5.0], z: [0.0, 3.0]}
outlets:
  - {wall: east, span: [1.0, 5.0], z: [0.0, 3.0]}
robot_radius: 0.25
spawn: [1.0, 1.0, 0.0]
