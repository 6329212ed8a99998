# An additional room of the geometry study: a 9 x 7 m room ventilated from the south wall to the
# north wall around a full-height central column.
name: study_cross_flow
size: [9.0, 7.0, 3.0]
resolution: 0.1
obstacles:
  - {min: [4.0, 3.0, 0.0], max: [5.0, 4.0, 3.0]}
inlets:
  - {wall: south, span: [3.0, 6.0], z: [0.0, 3.0]}
outlets:
  - {wall: north, span: [1.0, 3.0], z: [0.0, 3.0]}
robot_radius: 0.25
spawn: [1.0, 1.0, 0.0]
