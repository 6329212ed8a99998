import numpy as np

from smelldiff.flow.field import FlowField
from smelldiff.mapping.estimators import kernel_dmv_peak, plume_posterior, smoothed_peak, zone_centroid
from smelldiff.mapping.kernel_dmv import kernel_dmv
from smelldiff.mapping.zones import ZoneConfig, extract_zones
from smelldiff.sensing.sweep_map import SweepMap
from smelldiff.world import Grid

GRID = Grid(0.1, (40, 60))


def blob_map(centres, amps, sigma=0.3, every_row=1):
    xy = GRID.cell_centres()
    field = sum(a * np.exp(-((xy - c) ** 2).sum(-1) / (2 * sigma**2)) for c, a in zip(centres, amps, strict=True))
    count = np.zeros(GRID.shape, dtype=int)
    count[::every_row] = 1
    return SweepMap("ethanol", GRID, field * (count > 0), count)


def test_zones_of_two_blobs():
    m = blob_map([np.array([1.55, 1.05]), np.array([4.45, 2.95])], [10.0, 6.0])
    zones, smooth = extract_zones(m, ZoneConfig(sigma=0.1))
    assert len(zones) == 2
    np.testing.assert_allclose(zones[0].peak_position, [1.55, 1.05])
    np.testing.assert_allclose(zones[1].peak_position, [4.45, 2.95])
    assert zones[0].peak > zones[1].peak and zones[0].area > 0.1
    assert all(z.threshold == max(0.1, 0.3 * np.nanmax(smooth)) for z in zones)


def test_no_detection_gives_no_zone():
    m = blob_map([np.array([3.0, 2.0])], [0.05])
    zones, _ = extract_zones(m)
    assert zones == []


def test_peak_and_centroid_of_a_symmetric_plume_between_lanes():
    source = np.array([3.05, 2.05])
    m = blob_map([source], [8.0], sigma=0.4, every_row=5)  # lanes every 0.5 m
    zones, smooth = extract_zones(m)
    z = zones[0]
    assert np.linalg.norm(smoothed_peak(z, smooth).position - source) <= 0.15
    assert np.linalg.norm(zone_centroid(z, smooth, GRID).position - source) <= 0.1


def test_plume_posterior_recovers_a_model_plume():
    wind = np.zeros(GRID.shape + (2,))
    wind[..., 0] = 0.5
    flow = FlowField(wind, GRID, np.ones(GRID.shape, dtype=bool))
    source = np.array([1.05, 2.05])
    xy = GRID.cell_centres()
    d = xy[..., 0] - source[0]
    r = xy[..., 1] - source[1]
    var = 0.01 + 2 * 0.0025 * np.maximum(d, 0) / 0.5
    field = np.where(d > 0, np.sqrt(0.01 / var) * np.exp(-0.5 * r**2 / var), np.exp(-0.5 * (d**2 + r**2) / 0.01))
    count = np.ones(GRID.shape, dtype=int)
    m = SweepMap("ethanol", GRID, 5.0 * field, count)
    zones, _ = extract_zones(m)
    est = plume_posterior(zones[0], m, flow, np.ones(GRID.shape, dtype=bool), 0.0025)
    assert np.linalg.norm(est.position - source) <= 0.11
    assert est.method == "plume_posterior"


def test_kernel_dmv_on_a_constant_field_and_its_peak():
    rng = np.random.default_rng(0)
    pts = rng.uniform([0, 0], [6.0, 4.0], size=(400, 2))
    mean, var, conf = kernel_dmv(pts, np.full(400, 3.0), GRID)
    assert np.allclose(mean, 3.0) and np.allclose(var, 0.0) and conf.max() <= 1
    vals = 5 * np.exp(-((pts - [2.0, 2.0]) ** 2).sum(1) / 0.5)
    m = SweepMap.accumulate("ethanol", GRID, pts, vals)
    zones, _ = extract_zones(m, ZoneConfig(sigma=0.3))
    est = kernel_dmv_peak(zones[0], pts, vals, GRID)
    assert np.linalg.norm(est.position - [2.0, 2.0]) < 0.4
    windy = kernel_dmv_peak(zones[0], pts, vals, GRID, wind=np.tile([0.5, 0.0], (400, 1)))
    assert windy.method == "kernel_dmvw_peak"
