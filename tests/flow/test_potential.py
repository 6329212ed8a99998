"""Potential flow: no flux through any wall or obstacle face, mass conserved cell by cell."""

import numpy as np
import pytest

from smelldiff.flow.backends import PotentialFlow
from smelldiff.flow.navier_stokes import FLUID, OUTLET
from smelldiff.flow.potential import solve_potential_flow
from smelldiff.flow.room_flow import room_domain
from smelldiff.world import load_room


@pytest.mark.parametrize("world", ["arena", "reference_room"])
def test_zero_normal_velocity_on_every_wall_and_obstacle_face(world):
    room = load_room(world)
    domain = room_domain(room, 0.5)
    sol = solve_potential_flow(domain, 0.5)
    kind, inlet = domain.kind, (domain.wall_u != 0) | (domain.wall_v != 0)
    solid = (kind != FLUID) & (kind != OUTLET) & ~inlet
    # x faces between (j, i - 1) and (j, i); y faces between (j - 1, i) and (j, i)
    x_wall = (solid[:, :-1] & (kind[:, 1:] == FLUID)) | ((kind[:, :-1] == FLUID) & solid[:, 1:])
    y_wall = (solid[:-1, :] & (kind[1:, :] == FLUID)) | ((kind[:-1, :] == FLUID) & solid[1:, :])
    assert x_wall.sum() > 100 and y_wall.sum() > 100
    assert np.abs(sol.u[:, 1:-1][x_wall]).max() == 0.0
    assert np.abs(sol.v[1:-1, :][y_wall]).max() == 0.0
    div = (sol.u[:, 1:] - sol.u[:, :-1]) + (sol.v[1:, :] - sol.v[:-1, :])
    assert np.abs(div[kind == FLUID]).max() < 1e-9
    # what the inlets blow in leaves through the outlets
    inflow = sum(o.span[1] - o.span[0] for o in room.inlets) * 0.5
    x_out = ((kind[:, :-1] == FLUID) & (kind[:, 1:] == OUTLET))
    assert np.sum(sol.u[:, 1:-1][x_out]) * domain.h == pytest.approx(inflow, rel=1e-6)


def test_the_field_turns_around_walls_instead_of_crossing_them():
    room = load_room("arena")
    field = PotentialFlow(speed=0.5, cache=False).solve(room)
    assert np.all(field.velocity[~field.fluid] == 0)
    # just west of the first long wall (x = 6 m, y < 10 m) the wind runs along it, not into it
    iy, ix = room.grid2d.cell_of(np.array([5.95, 5.0]))
    u, v = field.velocity[iy, ix]
    assert abs(u) < 0.5 * abs(v)


def test_the_arena_plume_peaks_at_its_leak_not_against_a_wall():
    """Ethanol at (14, 14, 0.5) m in the arena: in potential flow the time-averaged field at the
    sensor height peaks beside the leak; a uniform wind blows the same plume through the walls and
    piles it up against the east wall, 10 m away."""
    from smelldiff.dispersion.domain import DispersionDomain
    from smelldiff.dispersion.filaments import FilamentConfig
    from smelldiff.dispersion.scene import AveragingConfig, time_averaged_plane
    from smelldiff.flow.backends import UniformFlow

    room = load_room("arena")
    source = np.array([14.0, 14.0, 0.5])
    peaks = {}
    for name, flow in (("potential", PotentialFlow(speed=0.5, cache=False)), ("uniform", UniformFlow((0.5, 0.0)))):
        domain = DispersionDomain.build(room, flow.solve(room))
        plane = time_averaged_plane(domain, "ethanol", source, FilamentConfig(obstacle_mode="slide"),
                                    AveragingConfig(duration=240.0, spin_up=60.0), seed=0, cache=False).values
        peaks[name] = room.grid2d.centre_of(np.array(np.unravel_index(np.argmax(plane), plane.shape)))
    assert np.linalg.norm(peaks["potential"] - source[:2]) <= 0.3
    assert np.linalg.norm(peaks["uniform"] - source[:2]) >= 5.0 and peaks["uniform"][0] > 23.0
