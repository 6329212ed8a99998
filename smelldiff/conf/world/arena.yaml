# The 24 m x 16 m execution arena (paper, Section "Integrated Gazebo Demonstrations"): three
# long walls and four crates, so the straight path from the spawn to any source is obstructed.
name: arena
size: [24.0, 16.0, 3.0]
resolution: 0.1
obstacles:
  - {min: [6.0, 0.0, 0.0], max: [7.0, 10.0, 2.0], name: wall_1}
  - {min: [12.0, 6.0, 0.0], max: [13.0, 16.0, 2.0], name: wall_2}
  - {min: [17.0, 0.0, 0.0], max: [18.0, 9.0, 2.0], name: wall_3}
  - {min: [3.0, 10.0, 0.0], max: [5.0, 12.0, 1.0], name: crate_1}
  - {min: [9.0, 12.0, 0.0], max: [10.5, 13.5, 1.0], name: crate_2}
  - {min: [14.5, 2.0, 0.0], max: [16.0, 3.5, 1.0], name: crate_3}
  - {min: [20.0, 11.0, 0.0], max: [22.0, 12.5, 1.0], name: crate_4}
inlets:
  - {wall: west, span: [4.0, 12.0], z: [0.0, 3.0], name: west_inlet}
outlets:
  - {wall: east, span: [4.0, 12.0], z: [0.0, 3.0], name: east_outlet}
robot_radius: 0.25
spawn: [2.0, 2.0, 0.0]
