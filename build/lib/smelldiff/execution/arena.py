"""The MuJoCo arena of a room: walls and box obstacles as static geoms, and a quadruped-sized base
on planar x / y / yaw joints driven by velocity actuators (what a legged robot's locomotion
controller accepts: a body velocity command)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smelldiff.world.room import Room


@dataclass(frozen=True)
class BaseSpec:
    """The base: footprint and mass of a small quadruped (Unitree Go1 class: about 12 kg, a
    0.25 m collision radius as the planners' robot radius), and the limits of its locomotion
    controller. Velocity 0.8 m/s and yaw rate 1.5 rad/s are a walking gait's usual command range;
    acceleration 1.0 m/s^2 and 3.0 rad/s^2; the commanded velocity reaches the body through a
    first-order lag of 0.15 s (gait transitions of a legged controller)."""

    radius: float = 0.25  # m, collision cylinder
    height: float = 0.30  # m
    mass: float = 12.0  # kg
    max_speed: float = 0.8  # m/s
    max_yaw_rate: float = 1.5  # rad/s
    max_accel: float = 1.0  # m/s^2
    max_yaw_accel: float = 3.0  # rad/s^2
    lag: float = 0.15  # s, first-order command lag
    gain: float = 400.0  # N s/m of the velocity actuators (the body tracks the lagged command in ~0.03 s)


WALL = 0.1  # m, thickness of the wall geoms outside the room (they cover the border cells as the rasters do)


def _box(name: str, lo, hi, rgba: str) -> str:
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    c, h = (lo + hi) / 2, (hi - lo) / 2
    return (f'<geom name="{name}" type="box" pos="{c[0]:.6g} {c[1]:.6g} {c[2]:.6g}" '
            f'size="{h[0]:.6g} {h[1]:.6g} {h[2]:.6g}" rgba="{rgba}" contype="1" conaffinity="1"/>')


def arena_xml(room: Room, base: BaseSpec = BaseSpec(), timestep: float = 0.005) -> str:
    """MJCF of the room: floor, four walls occupying the border cells, every obstacle box, the base."""
    sx, sy, sz = (float(v) for v in room.size)
    r = room.resolution
    walls = {"wall_west": ([-WALL, -WALL, 0], [r, sy + WALL, sz]), "wall_east": ([sx - r, -WALL, 0],
                                                                                 [sx + WALL, sy + WALL, sz]),
             "wall_south": ([-WALL, -WALL, 0], [sx + WALL, r, sz]), "wall_north": ([-WALL, sy - r, 0],
                                                                                   [sx + WALL, sy + WALL, sz])}
    geoms = [_box(n, lo, hi, "0.6 0.6 0.6 0.3") for n, (lo, hi) in walls.items()]
    geoms += [_box(f"obstacle_{i}", b.min, b.max, "0.55 0.4 0.3 1") for i, b in enumerate(room.obstacles)]
    z = base.height / 2 + 0.02
    inertia_yaw = 0.5 * base.mass * base.radius**2
    return f"""<mujoco model="{room.name}">
  <option timestep="{timestep}" gravity="0 0 0"/>
  <visual><global offwidth="960" offheight="720"/></visual>
  <worldbody>
    <light pos="{sx / 2} {sy / 2} {4 * sz}" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="{sx} {sy} 0.1" pos="{sx / 2} {sy / 2} 0" rgba="0.9 0.9 0.88 1"
          contype="0" conaffinity="0"/>
    {chr(10).join('    ' + g for g in geoms).strip()}
    <body name="base" pos="0 0 {z}">
      <joint name="x" type="slide" axis="1 0 0" damping="0"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0"/>
      <joint name="yaw" type="hinge" axis="0 0 1" damping="0"/>
      <geom name="base" type="cylinder" size="{base.radius} {base.height / 2}" mass="{base.mass}"
            rgba="0.2 0.35 0.8 1" contype="1" conaffinity="1"/>
      <geom name="heading" type="box" size="{base.radius * 0.6} 0.03 0.02" pos="{base.radius * 0.5} 0 {base.height / 2}"
            rgba="1 1 1 1" contype="0" conaffinity="0" mass="0.001"/>
      <inertial pos="0 0 0" mass="{base.mass}" diaginertia="{inertia_yaw} {inertia_yaw} {inertia_yaw}"/>
    </body>
  </worldbody>
  <actuator>
    <velocity name="vx" joint="x" kv="{base.gain}" ctrlrange="{-2 * base.max_speed} {2 * base.max_speed}"/>
    <velocity name="vy" joint="y" kv="{base.gain}" ctrlrange="{-2 * base.max_speed} {2 * base.max_speed}"/>
    <velocity name="wz" joint="yaw" kv="{base.gain * inertia_yaw / base.mass}"
              ctrlrange="{-2 * base.max_yaw_rate} {2 * base.max_yaw_rate}"/>
  </actuator>
</mujoco>"""


def arena_model(room: Room, base: BaseSpec = BaseSpec(), timestep: float = 0.005):
    """The compiled ``mujoco.MjModel`` of :func:`arena_xml`."""
    import mujoco

    return mujoco.MjModel.from_xml_string(arena_xml(room, base, timestep))
