import numpy as np
import pytest

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.flow.backends import UniformFlow
from smelldiff.sensing.local_look import LocalLookConfig, look_stations, look_trajectory
from smelldiff.sensing.sensors import Anemometer, MOXSensor, PIDSensor, SensorError, make_sensor
from smelldiff.sensing.sweep import (
    SweepConfig,
    SweepPathError,
    check_sweep_path,
    repeated_path,
    run_sweep,
    sample_positions,
)
from smelldiff.sensing.sweep_map import SweepFileError, SweepMap, load_sweep_map
from smelldiff.world import Grid, PlanningMaps, load_room


def test_pid_noise_is_seeded_and_gaden_blind_to_methane():
    ppm = np.linspace(0, 10, 50)
    a = PIDSensor("ethanol", noise_std=0.5).read(ppm, 0.1, np.random.default_rng(1))
    b = PIDSensor("ethanol", noise_std=0.5).read(ppm, 0.1, np.random.default_rng(1))
    np.testing.assert_array_equal(a, b)
    assert a.min() >= 0
    assert PIDSensor("methane", gaden_response=True).read(ppm, 0.1, None).max() == 0
    np.testing.assert_allclose(PIDSensor("ethanol", gaden_response=True).read(ppm, 0.1, None), ppm / 10.47)


def test_mox_response_lag_and_inverse():
    mox = MOXSensor("ethanol", "TGS2620")
    assert mox.units == "Ohm"
    steady = mox.steady_ratio(np.array([0.0, 10.0, 30.0, 100.0]))
    assert steady[0] == mox.s_air and np.all(np.diff(steady) < 0)  # resistance falls with gas
    step = np.r_[np.zeros(10), np.full(400, 50.0), np.zeros(400)]
    ohm = mox.read(step, 0.1)
    assert ohm[0] == pytest.approx(mox.s_air * mox.r0)
    fall = np.argmax(ohm[10:] < 0.5 * (ohm[0] + ohm[409]))  # rise time (tau 2.96 s)
    recover = np.argmax(ohm[410:] > 0.5 * (ohm[0] + ohm[409]))  # decay time (tau 15.71 s)
    assert recover > 2 * fall
    np.testing.assert_allclose(mox.to_ppm(mox.steady_ratio(np.array([5.0, 20.0])) * mox.r0), [5.0, 20.0])
    with pytest.raises(SensorError, match="no published response for 'chlorine'"):
        MOXSensor("chlorine")
    with pytest.raises(SensorError, match="unknown sensor kind"):
        make_sensor("laser", "ethanol")


def test_anemometer_noise():
    speed, direction = Anemometer().read(np.tile([1.0, 0.0], (2000, 1)), np.random.default_rng(0))
    assert abs(direction.std() - 0.1) < 0.01 and abs(speed.mean() - 1.0) < 0.01


def test_sweep_map_accumulates_and_round_trips(tmp_path):
    g = Grid(0.1, (3, 4))
    m = SweepMap.accumulate("ethanol", g, np.array([[0.05, 0.05], [0.06, 0.04], [0.35, 0.25], [9.0, 9.0]]),
                            np.array([1.0, 3.0, 5.0, 7.0]))
    assert m.count[0, 0] == 2 and m.mean[0, 0] == 2.0 and m.mean[2, 3] == 5.0 and m.count.sum() == 3
    m2 = load_sweep_map(m.save(tmp_path / "m.npz"))
    np.testing.assert_array_equal(m2.mean, m.mean)
    (tmp_path / "bad.npz").write_text("x")
    with pytest.raises(SweepFileError, match="not a readable sweep file"):
        load_sweep_map(tmp_path / "bad.npz")


def test_bad_sweep_paths():
    maps = PlanningMaps(load_room("reference_room"))
    with pytest.raises(SweepPathError, match="leaves the room"):
        check_sweep_path(np.array([[1.0, 1.0, 0.5], [11.0, 1.0, 0.5]]), maps)
    with pytest.raises(SweepPathError, match="enters an obstacle"):
        check_sweep_path(np.array([[1.0, 3.0, 0.5], [8.0, 3.0, 0.5]]), maps)


def test_sample_positions_follow_the_path_at_speed():
    path = np.array([[0.0, 0.0, 0.5], [2.0, 0.0, 0.5], [2.0, 1.0, 0.5]])
    t, p = sample_positions(path, 0.5, 2.0)
    assert len(t) == 13 and np.allclose(p[4], [1.0, 0.0, 0.5]) and np.allclose(p[-1], [2.0, 1.0, 0.5])


def test_time_resolved_sweep_sees_the_plume():
    room = load_room("planning_map")
    domain = DispersionDomain.build(room, UniformFlow((0.5, 0.0)).solve(room))
    path = np.array([[3.0, 0.6, 0.5], [3.0, 5.4, 0.5], [3.5, 5.4, 0.5], [3.5, 0.6, 0.5]])  # across the plume
    source = np.array([[1.0, 5.0, 0.5]])
    maps, record = run_sweep(domain, {"ethanol": source}, path, SweepConfig(spin_up=20.0), FilamentConfig(), seed=2)
    m = maps["ethanol"]
    assert m.count.sum() == len(record["times"]) and m.mean.max() > 0.1
    again, _ = run_sweep(domain, {"ethanol": source}, path, SweepConfig(spin_up=20.0), FilamentConfig(), seed=2)
    np.testing.assert_array_equal(again["ethanol"].mean, m.mean)
    with pytest.raises(ValueError, match="multiple of dt"):
        run_sweep(domain, {"ethanol": source}, path, SweepConfig(sample_rate=3.0), FilamentConfig())


def test_a_sweep_of_two_passes_runs_the_path_back_and_averages_both():
    path = np.array([[0.0, 0.0, 0.5], [2.0, 0.0, 0.5], [2.0, 1.0, 0.5]])
    np.testing.assert_array_equal(repeated_path(path, 1), path)
    np.testing.assert_array_equal(repeated_path(path, 3), path[[0, 1, 2, 1, 0, 1, 2]])
    with pytest.raises(ValueError, match="passes"):
        SweepConfig(passes=0)
    room = load_room("planning_map")
    domain = DispersionDomain.build(room, UniformFlow((0.5, 0.0)).solve(room))
    lane = np.array([[3.0, 0.6, 0.5], [3.0, 5.4, 0.5]])
    source = np.array([[1.0, 5.0, 0.5]])
    one, rec1 = run_sweep(domain, {"ethanol": source}, lane, SweepConfig(spin_up=20.0), FilamentConfig(), seed=2)
    two, rec2 = run_sweep(domain, {"ethanol": source}, lane, SweepConfig(spin_up=20.0, passes=2), FilamentConfig(),
                          seed=2)
    assert len(rec2["times"]) == 2 * len(rec1["times"]) - 1  # back along the lane, the turn sampled once
    m = two["ethanol"]
    assert m.count.sum() == len(rec2["times"]) and m.count.sum() > one["ethanol"].count.sum()
    np.testing.assert_array_equal(rec2["positions"][:len(rec1["times"])], rec1["positions"])  # the first pass
    assert not (one["ethanol"].observed & ~m.observed).any()  # every cell of the first pass is still seen
    columns = [np.flatnonzero(x.observed.any(axis=0)).tolist() for x in (m, one["ethanol"])]
    assert columns[0] == columns[1]  # on the lane alone, the way back sampling between the first pass's points


def test_a_second_look_dwells_at_free_stations_around_the_peak_and_leaves_the_sweep_unchanged():
    room = load_room("planning_map")
    maps = PlanningMaps(room)
    look = LocalLookConfig(radius=0.4, spacing=0.2, dwell=2.0)
    stations = look_stations([1.0, 3.0], maps, look)
    assert len(stations) == 13  # the lattice points within 0.4 m: 1 + 4 + 4 + 4
    assert np.all(np.hypot(*(stations - [1.0, 3.0]).T) <= 0.4 + 1e-9)
    assert np.abs(np.diff(stations, axis=0)).max() <= 0.4 + 1e-9  # row by row, alternating: short hops
    cells = maps.grid.cell_of(look_stations([0.05, 3.0], maps, look))
    assert len(cells) and not maps.inflated[tuple(cells.T)].any()  # by the wall: only free stations
    with pytest.raises(ValueError, match="local look"):
        LocalLookConfig(0.4, 0.2, 0.0)
    ridge = np.column_stack([np.full(11, 1.0), np.arange(2.0, 3.01, 0.1)])  # a credible region along y, clear
    around = look_stations(ridge, maps, LocalLookConfig(radius=0.2, spacing=0.2, dwell=2.0))
    assert len(around) == 3 * 6 + 2  # y 2.0..3.0 at x 0.8, 1.0, 1.2, and y 1.8 and 3.2 at x 1.0
    assert np.all(np.min(np.linalg.norm(around[:, None] - ridge[None], axis=2), axis=1) <= 0.2 + 1e-9)
    capped = look_stations(ridge, maps, LocalLookConfig(radius=0.2, spacing=0.2, dwell=2.0, max_stations=8))
    assert 0 < len(capped) <= 8  # the lattice widens until the stations fit
    with pytest.raises(ValueError, match="max_stations"):
        LocalLookConfig(0.4, 0.2, 1.0, max_stations=0)
    positions, dwelling = look_trajectory(np.array([2.0, 3.0, 0.5]), stations, 0.5, 2.0, 2.0)
    assert np.all(positions[:, 2] == 0.5)
    assert dwelling.sum() == 4 * len(stations)  # 2 s at 2 Hz at each station
    np.testing.assert_array_equal(np.unique(positions[dwelling][:, :2], axis=0), np.unique(stations, axis=0))
    assert np.linalg.norm(np.diff(positions, axis=0), axis=1).max() <= 0.25 + 1e-9  # 0.5 m/s at 2 Hz

    domain = DispersionDomain.build(room, UniformFlow((0.5, 0.0)).solve(room))
    lane = np.array([[3.0, 0.6, 0.5], [3.0, 5.4, 0.5]])
    source = {"ethanol": np.array([[1.0, 5.0, 0.5]])}
    config = SweepConfig(spin_up=20.0, noise_std=0.3)
    plain, _ = run_sweep(domain, source, lane, config, FilamentConfig(), seed=2)
    with pytest.raises(ValueError, match="where to look"):
        run_sweep(domain, source, lane, config, FilamentConfig(), seed=2, look=look)
    centres = []
    sweep, rec = run_sweep(domain, source, lane, config, FilamentConfig(), seed=2, look=look,
                           centre=lambda m: centres.append(m["ethanol"].mean.copy()) or np.array([2.6, 5.0]))
    np.testing.assert_array_equal(sweep["ethanol"].mean, plain["ethanol"].mean)  # noise draws included
    np.testing.assert_array_equal(centres[0], plain["ethanol"].mean)  # the look is placed from the sweep alone
    looked = rec["looked"]["ethanol"]
    assert looked.count.sum() == plain["ethanol"].count.sum() + rec["dwelling"].sum()
    assert np.all(np.hypot(*(rec["stations"] - [2.6, 5.0]).T) <= 0.4 + 1e-9)
    new = looked.observed & ~plain["ethanol"].observed
    assert new.sum() >= 8 and looked.mean[new].max() > 0  # off the lane, between lane and source: gas seen


def test_further_looks_follow_the_centre_of_the_maps_so_far_and_stop_when_it_says_so():
    room = load_room("planning_map")
    domain = DispersionDomain.build(room, UniformFlow((0.5, 0.0)).solve(room))
    lane = np.array([[3.0, 0.6, 0.5], [3.0, 5.4, 0.5]])
    source = {"ethanol": np.array([[1.0, 5.0, 0.5]])}
    config, look = SweepConfig(spin_up=20.0, noise_std=0.3), LocalLookConfig(radius=0.4, spacing=0.2, dwell=2.0)
    seen, where = [], [np.array([2.6, 5.0]), np.array([1.8, 5.0]), np.array([1.2, 5.0])]

    def centre(maps):
        seen.append(int(maps["ethanol"].count.sum()))
        return where[len(seen) - 1] if len(seen) <= len(where) else None

    one, rec1 = run_sweep(domain, source, lane, config, FilamentConfig(), seed=2, look=look,
                          centre=lambda m: where[0])
    sweep, rec = run_sweep(domain, source, lane, config, FilamentConfig(), seed=2, look=look, centre=centre, looks=3)
    np.testing.assert_array_equal(sweep["ethanol"].mean, one["ethanol"].mean)
    assert rec["looks"] == 3 and rec1["looks"] == 1 and len(seen) == 3  # the third look asks no further
    swept = int(sweep["ethanol"].count.sum())
    sizes = [len(look_stations(w, PlanningMaps(room), look)) for w in where]
    assert len(rec["stations"]) == sum(sizes) and rec["dwelling"].sum() == 4 * sum(sizes)  # 2 s at 2 Hz each
    np.testing.assert_array_equal(rec["stations"][:sizes[0]], rec1["stations"])  # the first look as alone
    assert np.all(np.hypot(*(rec["stations"][sizes[0]:sizes[0] + sizes[1]] - where[1]).T) <= 0.4 + 1e-9)
    # each further look is placed from the maps so far: the sweep and the earlier looks' dwelling readings
    assert seen == [swept, swept + 4 * sizes[0], swept + 4 * (sizes[0] + sizes[1])]
    assert rec["looked"]["ethanol"].count.sum() == swept + rec["dwelling"].sum()
    stop = run_sweep(domain, source, lane, config, FilamentConfig(), seed=2, look=look, looks=3,
                     centre=lambda m, calls=[]: calls.append(1) or (where[0] if len(calls) == 1 else None))[1]
    assert stop["looks"] == 1 and len(stop["stations"]) == sizes[0]  # no centre after the first: one look
    with pytest.raises(ValueError, match="looks must be a whole number >= 1"):
        run_sweep(domain, source, lane, config, FilamentConfig(), seed=2, look=look, centre=centre, looks=0)
