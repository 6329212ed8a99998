# The geometry study's room (paper, Section "Obstacle-Aware Source Estimation"): one
# rectangular obstacle in a 10 x 6 x 3 m room, inlet on the west wall, outlet on the east wall.
name: reference_room
size: [10.0, 6.0, 3.0]
resolution: 0.1
obstacles:
  - {min: [4.0, 2.4, 0.0], max: [5.0, 3.6, 1.5], name: block}
inlets:
  - {wall: west, span: [2.0, 4.0], z: [0.0, 3.0], name: west_inlet}
outlets:
  - {wall: east, span: [2.0, 4.0], z: [0.0, 3.0], name: east_outlet}
robot_radius: 0.25
spawn: [1.0, 1.0, 0.0]
