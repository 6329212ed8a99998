"""Clearance guidance: the paper's waypoint step, the segment-aware step and the schedules."""

import numpy as np
import pytest
import torch

from smelldiff.diffusion.guidance import ClearanceGuidance, Guidance
from smelldiff.world import PlanningMaps, load_room, path_segment_validity
from smelldiff.world.frame import from_normalised, to_normalised


@pytest.fixture(scope="module")
def maps():
    return PlanningMaps(load_room("planning_map"))


def corner_cut(maps):
    """A route whose middle segment passes 0.2 m above the crate of planning_map at x 6.6-7.8 m,
    y 1.6-2.4 m (closer than the robot radius) while every waypoint is over 0.9 m from everything."""
    xy = np.array([[5.6, 2.6], [5.65, 2.6], [8.75, 2.6], [8.8, 2.6]])
    return torch.tensor(to_normalised(xy, maps.grid.extent)[None], dtype=torch.float32)


def test_paper_guidance_pushes_waypoints_away_from_obstacles(maps):
    guide = Guidance().for_map(maps.clearance, maps.grid, 64)
    near = torch.tensor([[[2.0 * 1.9 / 10 - 1, 2.0 * 2.5 / 6 - 1]]])  # 0.1 m west of the first wall
    moved = guide(near, 10)
    assert moved[0, 0, 0] < near[0, 0, 0]  # pushed west, away from the box at x = 2.0
    far_xy = np.argwhere(maps.clearance > 1.0)[0]  # a cell well clear of everything
    far = torch.tensor(to_normalised(maps.grid.centre_of(far_xy), maps.grid.extent)[None, None], dtype=torch.float32)
    assert torch.equal(guide(far, 10), far)
    assert Guidance(scale=0.0).for_map(maps.clearance, maps.grid, 64) is None


def test_the_step_on_a_linear_clearance_field_is_the_capped_gradient_step(maps):
    # D = 0.1 m per column (gradient 0.1 m per cell along +x): a waypoint 0.2 m from the wall with a
    # 0.38 m band is short by 0.18 m, so it moves min(scale 0.1, 0.18) m along +x
    grid = maps.grid
    clearance = np.tile(grid.resolution * np.arange(grid.shape[1], dtype=float), (grid.shape[0], 1))
    x = torch.tensor(to_normalised(np.array([[2.5, 30.5]]) * grid.resolution, grid.extent)[None],
                     dtype=torch.float32)  # the centre of column 2 (D = 0.2 m), row 30
    for scale, moved_m in ((0.5, 0.05), (5.0, 0.18)):
        g = ClearanceGuidance(clearance, grid, Guidance(scale=scale, activation=0.38))
        d = from_normalised(g(x, 3)[0].numpy(), grid.extent) - from_normalised(x[0].numpy(), grid.extent)
        np.testing.assert_allclose(d[0], [moved_m, 0.0], atol=1e-5)


def test_segment_guidance_moves_a_segment_the_waypoint_step_cannot_see(maps):
    x = corner_cut(maps)
    paper, segments = (ClearanceGuidance(maps.clearance, maps.grid, g)
                       for g in (Guidance(), Guidance(segment_points=4)))
    # iterate each step as the sampler would, no noise: only the segment-aware step frees the route
    a, b = x.clone(), x.clone()
    for t in range(63, -1, -1):
        a, b = paper(a, t), segments(b, t)
        a[:, 0], a[:, -1], b[:, 0], b[:, -1] = x[:, 0], x[:, -1], x[:, 0], x[:, -1]
    valid = [path_segment_validity(maps.inflated, 0.1, from_normalised(p[0].numpy(), maps.grid.extent)).sum()
             for p in (x, a, b)]
    cells = maps.grid.cell_of(from_normalised(x[0].numpy(), maps.grid.extent))
    assert maps.clearance[cells[1:-1, 0], cells[1:-1, 1]].min() > 0.9  # no free waypoint in the activation band
    assert valid[0] == valid[1] == 2  # so the waypoint step leaves the cut segment as it is
    assert valid[2] == 3  # the segment-aware step frees it


def test_segment_step_never_exceeds_the_largest_shortfall(maps):
    g = ClearanceGuidance(maps.clearance, maps.grid, Guidance(scale=1e6, segment_points=4))
    x = torch.rand(8, 32, 2) * 1.8 - 0.9
    moved = g(x, 5)
    step_m = ((moved - x) / g.to_normalised).norm(dim=-1)
    assert float(step_m.max()) <= 0.9 + 1e-5  # capped by activation - D <= activation


def test_schedules(maps):
    x = torch.rand(4, 32, 2) * 1.8 - 0.9
    late = ClearanceGuidance(maps.clearance, maps.grid, Guidance(last_steps=16), 64)
    assert torch.equal(late(x, 16), x) and torch.equal(late(x, 63), x)
    full = ClearanceGuidance(maps.clearance, maps.grid, Guidance(), 64)
    assert torch.equal(late(x, 3), full(x, 3))
    ramp = ClearanceGuidance(maps.clearance, maps.grid, Guidance(ramp=True), 64)
    assert ramp.weight(63) == pytest.approx(1 / 64) and ramp.weight(0) == 1.0


def test_final_iterations_repeat_the_step_after_the_last_denoising_step_only(maps):
    x = corner_cut(maps)
    one, final = (ClearanceGuidance(maps.clearance, maps.grid, Guidance(scale=1.0, activation=0.4, segment_points=4,
                                                                        final_iterations=k)) for k in (0, 7))
    assert torch.equal(final(x, 5), one(x, 5))  # only t = 0 iterates
    y = x
    for _ in range(8):  # one step and 7 more, the endpoints held
        y = one(y, 0)
        y[:, 0], y[:, -1] = x[:, 0], x[:, -1]
    z = final(x, 0)
    assert torch.equal(z[:, 1:-1], y[:, 1:-1])
    valid = [path_segment_validity(maps.inflated, 0.1, from_normalised(p[0].numpy(), maps.grid.extent)).sum()
             for p in (one(x, 0), z)]
    assert valid == [2, 3]  # one capped step leaves the cut segment short of the band; eight free it
    # stopping once no point is in the band changes nothing: a batch against all 33 steps taken
    g = ClearanceGuidance(maps.clearance, maps.grid, Guidance(scale=0.5, activation=0.38, segment_points=2,
                                                              final_iterations=32))
    in_band = []
    for x in (corner_cut(maps), torch.rand(16, 32, 2, generator=torch.Generator().manual_seed(0)) * 1.8 - 0.9):
        y, _ = g.displace(x, 0.5)
        in_band.append([])
        for _ in range(32):
            y[:, 0], y[:, -1] = x[:, 0], x[:, -1]
            y, active = g.displace(y, 0.5)
            in_band[-1].append(active)
        assert torch.equal(g(x, 0), y)
    assert not any(in_band[0][8:]) and all(in_band[1])  # the corner cut leaves the band early, the batch never


def second_differences(x):
    return float(((x[:, 2:] - 2 * x[:, 1:-1] + x[:, :-2]) ** 2).sum())


def test_the_covariant_step_bends_the_stretch_around_a_push(maps):
    # 32 waypoints 0.2 m above the crate (x 6.6-7.8 m): those over it are pushed north, the rest are clear
    xy = np.stack([np.linspace(5.6, 8.8, 32), np.full(32, 2.6)], axis=1)
    x = torch.tensor(to_normalised(xy, maps.grid.extent)[None], dtype=torch.float32)
    raw, bent = (ClearanceGuidance(maps.clearance, maps.grid, Guidance(scale=0.5, activation=0.38, smoothing=lam))
                 for lam in (None, 1.0))
    assert bent.smoother(32).shape == (30, 30) and raw.smoother(32).shape == (0, 0)
    a, b = raw.displace(x, 0.5)[0] - x, bent.displace(x, 0.5)[0] - x
    moved_a, moved_b = a[0].norm(dim=-1) > 1e-6, b[0].norm(dim=-1) > 1e-6
    assert 0 < moved_a.sum() < moved_b.sum() and not moved_b[0] and not moved_b[-1]  # endpoints held
    assert float(b[0, :, 1].min()) >= 0.0  # no waypoint pushed south, towards the crate
    torch.testing.assert_close(b[0].norm(dim=-1).max(), a[0].norm(dim=-1).max())  # the raw step's largest move
    assert second_differences(x + b) < second_differences(x + a)  # a bend, not a kink


def test_recurrence_repeats_the_guided_steps_only(maps):
    g = ClearanceGuidance(maps.clearance, maps.grid, Guidance(last_steps=4, recurrence=3), 64)
    assert [g.repeats(t) for t in (63, 4, 3, 0)] == [1, 1, 3, 3]
    assert ClearanceGuidance(maps.clearance, maps.grid, Guidance(scale=0.0, recurrence=3), 64).repeats(0) == 1


@pytest.mark.parametrize("bad", [{"scale": -1.0}, {"scale": float("nan")}, {"activation": 0.0},
                                 {"segment_points": -1}, {"last_steps": 0}, {"final_iterations": -1},
                                 {"smoothing": 0.0}, {"smoothing": float("inf")}, {"recurrence": 0}])
def test_bad_guidance_is_named(bad):
    with pytest.raises(ValueError, match="guidance " + next(iter(bad))):
        Guidance(**bad)
