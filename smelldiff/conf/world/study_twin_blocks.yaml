# An additional room of the geometry study (paper: three more solved rooms): two staggered blocks
# in a 10 x 6 m room, inlet west, outlet east.
name: study_twin_blocks
size: [10.0, 6.0, 3.0]
resolution: 0.1
obstacles:
  - {min: [3.0, 1.0, 0.0], max: [3.8, 2.6, 1.5]}
  - {min: [6.2, 3.4, 0.0], max: [7.0, 5.0, 1.5]}
inlets:
  - {wall: west, span: [1.5, 4.5], z: [0.0, 3.0]}
outlets:
  - {wall: east, span: [1.5, 4.5], z: [0.0, 3.0]}
robot_radius: 0.25
spawn: [1.0, 1.0, 0.0]
