# An additional room of the geometry study: an 8 x 6 m room with the inlet low on the west wall,
# the outlet high on the east wall and a long low block between them.
name: study_offset_vents
size: [8.0, 6.0, 3.0]
resolution: 0.1
obstacles:
  - {min: [3.5, 2.2, 0.0], max: [5.1, 2.8, 1.5]}
inlets:
  - {wall: west, span: [0.5, 2.5], z: [0.0, 3.0]}
outlets:
  - {wall: east, span: [3.5, 5.5], z: [0.0, 3.0]}
robot_radius: 0.25
spawn: [1.0, 1.0, 0.0]
