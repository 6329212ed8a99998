import json

import numpy as np
import pytest

from smelldiff.correction.gate import forward_match, gate_decision, ray_distance
from smelldiff.eval.correction.analysis import fit_threshold_gate, method_rows, study_arrays
from smelldiff.eval.correction.map_matching import (
    SMOOTHING_CELLS,
    MapLibrary,
    choose_matching,
    choose_shift_matching,
    choose_smoothed_matching,
    estimate_sources,
    fit_map_gate,
    match_sources,
    shift_estimates,
    shift_hypotheses,
    smooth_maps,
)
from smelldiff.eval.correction.study import (
    StudyMapsError,
    generate_study,
    load_maps,
    load_records,
    source_positions,
    study_config,
)
from smelldiff.world.room import load_room

SMALL = dict(inlets=[0.5, 1.0], spacing=2.0, maps=True,
             averaging={"duration": 90.0, "spin_up": 30.0, "sample_every": 1.0},
             sweep={"speed": 1.0, "sample_rate": 2.0, "spin_up": 20.0, "sensor": "pid"}, lane_spacing=1.0)


@pytest.fixture(scope="module")
def small_study(tmp_path_factory):
    cfg = study_config(**SMALL)
    folder = tmp_path_factory.mktemp("study")
    return cfg, folder, generate_study(cfg, folder, workers=1, progress=False)


def test_study_flow_names_a_flow_config_entry():
    from smelldiff.eval.correction.study import flow_backend
    from smelldiff.flow.backends import BuiltinFlow, OpenFOAMFlow

    backend = flow_backend("openfoam", 0.5)
    assert isinstance(backend, OpenFOAMFlow) and backend.speed == 0.5
    assert isinstance(flow_backend({}, 0.1), BuiltinFlow)
    with pytest.raises(ValueError, match="unknown flow config 'openfom'"):
        flow_backend("openfom", 0.5)
    with pytest.raises(ValueError, match="study setting flow: a config holds plain values"):
        study_config(flow=backend)  # a built backend, not its name or settings


def test_positions_keep_clear_of_obstacles_and_walls():
    cfg = study_config()
    pts = source_positions(cfg)
    room = load_room(cfg.world)
    assert len(pts) > 150 and np.all(pts[:, 2] == cfg.z)
    for lo, hi in room.boxes(planar=True):
        assert not np.any(np.all((pts[:, :2] > lo - cfg.margin + 1e-9) & (pts[:, :2] < hi + cfg.margin - 1e-9), axis=1))
    assert pts[:, :2].min() >= cfg.margin and np.all(pts[:, :2] <= np.asarray(room.size[:2]) - cfg.margin)


def test_resuming_an_interrupted_study_gives_identical_records(small_study, tmp_path):
    cfg, folder, records = small_study
    assert len(records) == 2 * len(source_positions(cfg))
    part = tmp_path / "part"
    (part / "records").mkdir(parents=True)
    (part / "study.json").write_text((folder / "study.json").read_text())
    for r in records[: len(records) // 2]:  # half done, one write cut off mid-way
        (part / "records" / f"{r['id']}.json").write_text((folder / "records" / f"{r['id']}.json").read_text())
    (part / "records" / f"{records[-1]['id']}.tmp").write_text('{"schema": "smell')
    again = generate_study(cfg, part, workers=2, progress=False)
    assert json.dumps(again, sort_keys=True) == json.dumps(records, sort_keys=True)
    assert not list((part / "records").glob("*.tmp"))
    with pytest.raises(ValueError, match="another configuration"):
        generate_study(study_config(**(SMALL | {"spacing": 2.5})), part, progress=False)
    (part / "records" / f"{records[0]['id']}.json").write_text("{broken")
    with pytest.raises(ValueError, match="is damaged"):
        load_records(part)


def test_maps_do_not_change_the_study_key_and_are_kept_beside_records(small_study, tmp_path):
    cfg, folder, records = small_study
    assert study_config(**(SMALL | {"maps": False})).key() == cfg.key()
    assert study_config(**(SMALL | {"lattice_offset": 0.5})).key() != cfg.key()
    maps = load_maps(folder, [r["id"] for r in records], cfg)
    assert maps["sweep"].shape == maps["field"].shape == maps["observed"].shape and len(maps["sweep"]) == len(records)
    assert np.all(maps["sweep"][~maps["observed"]] == 0) and maps["sweep"].max() > 0
    shifted = source_positions(study_config(**(SMALL | {"lattice_offset": 0.5})))
    assert not {tuple(p) for p in shifted} & {tuple(p) for p in source_positions(cfg)}
    with pytest.raises(StudyMapsError, match="no maps"):
        load_maps(tmp_path, [records[0]["id"]], cfg)


def test_a_study_with_a_second_look_keeps_the_sweep_peaks_and_adds_dwelling_readings(small_study, tmp_path):
    cfg, folder, records = small_study
    look = study_config(**(SMALL | {"inlets": [1.0], "local_look": {"radius": 0.4, "spacing": 0.2, "dwell": 1.0}}))
    assert look.key() != cfg.key() and study_config(**(SMALL | {"local_look": None})).key() == cfg.key()
    with pytest.raises(ValueError, match="local_look must map each of"):
        study_config(local_look={"raduis": 0.4, "spacing": 0.2, "dwell": 1.0})
    with pytest.raises(ValueError, match="needs the filament physics"):
        study_config(physics="mean_field", local_look=look.local_look)
    looked = generate_study(look, tmp_path, workers=1, progress=False)
    plain = {r["id"]: r for r in records}
    assert len(looked) == len(source_positions(cfg))
    for r in looked:  # same seeds, same sweep: the observed peaks are the sweep's alone
        assert r["peaks"] == plain[r["id"]]["peaks"] and r["look_stations"] > 0
    ids = [r["id"] for r in looked]
    more, base = load_maps(tmp_path, ids, look), load_maps(folder, ids, cfg)
    assert np.all(more["observed"] >= base["observed"]) and more["observed"].sum() > base["observed"].sum()
    np.testing.assert_array_equal(more["field"], base["field"])


def test_map_matching_finds_the_library_map_and_breaks_ties_by_order():
    rng = np.random.default_rng(0)
    maps = rng.random((4, 6, 5))
    maps[3] = maps[0] * 7.0  # the same map at another scale: cosine similarity 1 as well
    sources = np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0], [4.0, 4.0]])
    lib = MapLibrary(maps, sources, sources + [[0.5, 0.0], [0.0, 0.0], [0.0, 0.0], [0.5, 0.0]],
                     np.array([1.0, 1.0, 0.5, 1.0]))
    for transform in ("linear", "sqrt", "log"):
        est, best = match_sources(maps[[0, 1]], np.array([1.0, 1.0]), lib, transform, 1)
        np.testing.assert_allclose(est, [[1.0, 1.0], [2.0, 2.0]])
        np.testing.assert_allclose(best, 1.0)
    est, _ = match_sources(maps[[0]], np.array([1.0]), lib, "linear", 2)
    np.testing.assert_allclose(est, [[2.5, 2.5]])  # both exact matches, whatever their order of equal scores
    est, _ = match_sources(maps[[2]], np.array([1.0]), lib, "linear", 1)
    assert not np.allclose(est, [[3.0, 3.0]])  # the library map at another inlet is never used
    excluded = np.array([[True, False, False, True]])
    est, _ = match_sources(maps[[0]], np.array([1.0]), lib, "linear", 1, excluded)
    np.testing.assert_allclose(est, [[2.0, 2.0]])
    # displacement transfer: the query's own peak moved back by its best matches' displacement (0.5 m in x)
    est, _ = match_sources(maps[[0]], np.array([1.0]), lib, "sqrt", 2, peaks=np.array([[7.0, 3.0]]))
    np.testing.assert_allclose(est, [[6.5, 3.0]])
    gate = fit_map_gate(np.array([[0.0, 0.0], [2.0, 0.0]]), np.zeros((2, 2)), np.array([False, True]))
    assert gate["train_f1"] == pytest.approx(1.0) and gate["tau"] == 0.25


def test_map_smoothing_averages_readings_over_visited_cells_only():
    maps = np.zeros((1, 9, 9))
    seen = np.zeros((1, 9, 9), dtype=bool)
    seen[0, :, 4] = True  # one visited lane reading 2.0; the rest unvisited
    maps[0, :, 4] = 2.0
    out = smooth_maps(maps, seen, 1.0)
    np.testing.assert_allclose(out[0, :, 2:7], 2.0)  # near the lane: the lane's reading, not diluted by zeros
    assert out[0, 0, 0] == 0.0  # four cells from any reading: no estimate
    assert smooth_maps(maps, seen, 0.0) is maps


def test_smoothing_width_is_chosen_by_leave_one_out_error():
    rng = np.random.default_rng(1)
    sources = np.array([[float(i), 0.0] for i in range(12)])
    clean = np.zeros((12, 8, 12))
    clean[np.arange(12), 4, np.arange(12)] = 1.0
    noisy = clean + 0.6 * rng.random(clean.shape)  # a speckle that smoothing averages out
    lib = MapLibrary(noisy, sources, sources, np.ones(12))
    own = np.eye(12, dtype=bool)
    seen = np.ones(noisy.shape, dtype=bool)
    choice, loo, smoothed = choose_smoothed_matching(noisy, seen, np.ones(12), sources, sources, lib, own)
    assert choice["smoothing_cells"] in SMOOTHING_CELLS and loo.shape == (12, 2)
    np.testing.assert_allclose(smoothed.maps, smooth_maps(noisy, seen, choice["smoothing_cells"]))
    errors = {}
    for sigma in SMOOTHING_CELLS:
        q = smooth_maps(noisy, seen, sigma)
        errors[sigma] = choose_matching(q, np.ones(12), sources, sources, lib.smoothed(sigma), own)[0]["loo_error"]
    assert choice["loo_error"] == min(errors.values())
    assert choice["smoothing_cells"] == min(s for s, e in errors.items() if e == min(errors.values()))


def _plumes(sources: np.ndarray, cell: float = 0.1, shape=(30, 40)) -> np.ndarray:
    """Elongated plumes (downwind along +x) of sources (N, 2) m on a grid of ``cell`` m."""
    y, x = (np.indices(shape) + 0.5) * cell
    dx = x[None] - sources[:, 0, None, None]
    dy = y[None] - sources[:, 1, None, None]
    return np.exp(-dy ** 2 / (2 * (0.15 + 0.1 * np.maximum(dx, 0)) ** 2)) * np.exp(-np.maximum(-dx, 0) ** 2 / 0.01) \
        * np.exp(-np.maximum(dx, 0) / 2.0)


def test_shift_refinement_places_a_source_between_library_positions():
    lattice = np.array([[x, y] for x in (0.5, 1.0, 1.5, 2.0) for y in (0.5, 1.0, 1.5, 2.0, 2.5)])
    lib = MapLibrary(_plumes(lattice), lattice, lattice, np.ones(len(lattice)))
    truth = np.array([[1.2, 1.3], [0.8, 2.2]])  # 2 and 3 cells from the nearest library position
    query = _plumes(truth)
    seen = np.zeros(query.shape, dtype=bool)
    seen[:, 2::5] = True  # lanes every 0.5 m, as a sweep sees the room
    plain, _ = match_sources(np.where(seen, query, 0.0), np.ones(2), lib, "linear", 1)
    assert np.linalg.norm(plain - truth, axis=1).min() >= 0.2 - 1e-9  # a lattice position at best
    for transform in ("linear", "sqrt"):
        hyp = shift_hypotheses(query, seen, np.ones(2), lib, 0.1, transform, radius=4, candidates=4)
        est = shift_estimates(*hyp, 4, 1)
        np.testing.assert_allclose(est, truth, atol=1e-9)  # the moved template is the query's own plume
        assert hyp[0].shape == (2, 4 * 81) and np.isclose(hyp[0].max(axis=1), 1.0).all()
        # a radius below the offset cannot reach it
        assert np.linalg.norm(shift_estimates(*hyp, 1, 1) - truth, axis=1).max() > 0.05
    # readings off the observed cells do not count
    noisy = np.where(seen, query, 5.0)
    np.testing.assert_allclose(shift_estimates(*shift_hypotheses(noisy, seen, np.ones(2), lib, 0.1, "sqrt"), 4, 1),
                               truth, atol=1e-9)
    # another inlet's templates and excluded ones are never used
    other = MapLibrary(lib.maps, lib.sources, lib.peaks, np.full(len(lattice), 0.5))
    unusable = shift_hypotheses(query, seen, np.ones(2), other, 0.1, "sqrt")
    assert np.isinf(unusable[0]).all() and np.isnan(shift_estimates(*unusable, 4, 3)).all()
    only_far = np.linalg.norm(lattice - truth[0], axis=1) > 0.8  # exclude the first query's neighbourhood
    excluded = np.vstack([~only_far, np.zeros(len(lattice), dtype=bool)])
    est = shift_estimates(*shift_hypotheses(query, seen, np.ones(2), lib, 0.1, "sqrt", excluded, 4, 4), 4, 1)
    assert np.linalg.norm(est[0] - truth[0]) > 0.3 and np.allclose(est[1], truth[1])
    with pytest.raises(ValueError, match="transform"):
        shift_hypotheses(query, seen, np.ones(2), lib, 0.1, "log")


def test_shift_refined_matching_is_chosen_when_it_beats_the_lattice():
    rng = np.random.default_rng(2)
    lattice = np.array([[x, y] for x in np.arange(0.5, 3.01, 0.5) for y in np.arange(0.5, 2.51, 0.5)])
    sources = lattice + rng.uniform(-0.2, 0.2, lattice.shape).round(1)  # off the lattice, on whole cells
    clean = _plumes(sources)
    maps = clean * rng.uniform(0.6, 1.4, clean.shape)  # the sweep's patchiness; the templates stay clean
    seen = np.zeros(maps.shape, dtype=bool)
    seen[:, 2::5] = True
    peaks = np.round(sources * 2) / 2  # observed peaks on the 0.5 m lanes
    lib = MapLibrary(maps, sources, peaks, np.ones(len(sources)), seen, clean)
    own = np.eye(len(sources), dtype=bool)
    choice, loo, chosen = choose_smoothed_matching(maps, seen, np.ones(len(sources)), sources, peaks, lib, own, 0.1)
    plain, _ = choose_smoothed_matching(maps, seen, np.ones(len(sources)), sources, peaks, lib, own)[:2]
    shift, shift_loo = choose_shift_matching(maps, seen, np.ones(len(sources)), sources, lib, 0.1, own)
    assert choice["mode"] == "shift" and choice["loo_error"] == shift["loo_error"] < plain["loo_error"]
    np.testing.assert_array_equal(loo, shift_loo)
    assert chosen is lib and choice["cell"] == 0.1
    # applying the choice to new queries (their own positions still in the library) finds them
    est = estimate_sources(choice, maps[:5], seen[:5], np.ones(5), chosen, peaks[:5])
    assert np.linalg.norm(est - sources[:5], axis=1).mean() < 0.05
    again = estimate_sources(choice, maps[:5], seen[:5], np.ones(5), chosen, peaks[:5])
    np.testing.assert_array_equal(est, again)


def test_split_keeps_every_position_on_one_side(small_study):
    cfg, _, records = small_study
    room = load_room(cfg.world)
    s = study_arrays(records + records[:3], "sweep_smoothed", room.boxes(planar=True), room.size[:2])
    assert s.n_duplicates == 3 and len(s.ids) == len(records)
    train = {tuple(p) for p in s.source[s.train]}
    evaluation = {tuple(p) for p in s.source[~s.train]}
    assert train and evaluation and train.isdisjoint(evaluation)


def test_gate_threshold_search_and_decision():
    ell = np.array([0.2, 0.6, 0.9, 3.0, np.inf, 0.4])
    speed = np.array([0.8, 0.7, 0.1, 0.9, 0.9, 0.05])
    truth = np.array([True, True, False, False, False, False])
    gate = fit_threshold_gate(ell, speed, truth)
    assert gate["train_f1"] == pytest.approx(1.0)
    assert gate["l_max"] == 0.75 and gate["u_min"] == pytest.approx(0.1)  # first perfect cell of the grid
    np.testing.assert_array_equal(gate_decision(ell, speed, gate), truth)


def test_forward_matching_averages_equidistant_sources_in_any_order():
    lib_peaks = np.array([[1.0, 1.0], [3.0, 1.0], [2.0, 2.5], [2.0, 1.0]])
    lib_sources = np.array([[0.0, 0.0], [4.0, 0.0], [9.0, 9.0], [5.0, 5.0]])
    lib_inlets = np.array([1.0, 1.0, 1.0, 0.5])
    query = np.array([[2.0, 1.0]])  # equidistant (1 m) from the first two; the third is farther
    est, ties = forward_match(query, np.array([1.0]), lib_peaks, lib_sources, lib_inlets)
    np.testing.assert_allclose(est, [[2.0, 0.0]])
    assert ties.tolist() == [2]
    perm = [1, 3, 0, 2]
    est2, _ = forward_match(query, np.array([1.0]), lib_peaks[perm], lib_sources[perm], lib_inlets[perm])
    np.testing.assert_array_equal(est, est2)
    same_inlet, _ = forward_match(query, np.array([0.5]), lib_peaks, lib_sources, lib_inlets)
    np.testing.assert_allclose(same_inlet, [[5.0, 5.0]])  # only the library case at the same inlet


def test_ray_distance_is_exact_against_the_obstacle():
    boxes = load_room("reference_room").boxes(planar=True)
    d = ray_distance(np.array([[2.0, 3.0], [2.0, 3.0], [2.0, 1.0], [2.0, 3.0]]),
                     np.array([[1.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [0.0, 0.0]]), boxes)
    assert d[0] == pytest.approx(2.0) and np.isinf(d[1:]).all()


def test_methods_table_on_the_small_study(small_study):
    cfg, folder, records = small_study
    room = load_room(cfg.world)
    s = study_arrays(records, "field_smoothed", room.boxes(planar=True), room.size[:2])
    if s.displaced[s.train].sum() < 2 or (~s.displaced[s.train]).sum() < 2:
        raise AssertionError("the small study lost its displaced training cases")
    maps = load_maps(folder, s.ids, cfg)["field"]
    rows, details = method_rows(s, maps)
    by = {r["method"]: r for r in rows}
    n_eval = int((~s.train).sum())
    assert by["map matching everywhere (dense library)"]["calls"] == f"{n_eval}/{n_eval}"
    assert details["map_matching"]["library_maps"] == int(s.train.sum()) and 0.25 <= details["map_gate"]["tau"] <= 3
    assert by["peak alone"]["calls"] == f"0/{n_eval}" and by["matching everywhere"]["calls"] == f"{n_eval}/{n_eval}"
    assert by["peak alone"]["improved"] == 0 and by["peak alone"]["degraded"] == 0
    base = np.linalg.norm(s.peak[~s.train] - s.source[~s.train], axis=1)
    assert by["peak alone"]["all mean"] == pytest.approx(base.mean())
    assert by["oracle gate (true displacement)"]["recall"] in (None, 1.0)


def test_correction_model_gates_matches_and_round_trips(tmp_path):
    from smelldiff.correction.model import CorrectionModel, CorrectionModelError
    from smelldiff.flow.backends import UniformFlow

    room = load_room("reference_room")
    flow = UniformFlow((1.0, 0.0)).solve(room)
    model = CorrectionModel(room.name, room.content_hash(), "ethanol", "sweep_smoothed", 1.0, 0.35,
                            [1.0, 1.0, 0.5], [[3.5, 3.0], [3.5, 3.0], [7.0, 1.0]], [[2.0, 3.0], [2.4, 3.2], [6.0, 1.0]])
    near = model.correct([3.4, 3.0], 1.0, flow, room.boxes(planar=True))  # 0.6 m upstream of the obstacle face
    assert near["fires"] and near["l_p"] == pytest.approx(0.6, abs=1e-9) and near["ties"] == 2
    np.testing.assert_allclose(near["corrected"], [2.2, 3.1])  # the two equidistant library sources averaged
    far = model.correct([1.0, 1.0], 1.0, flow, room.boxes(planar=True))  # the ray misses the obstacle
    assert not far["fires"] and far["corrected"] == [1.0, 1.0] and far["l_p"] is None
    with pytest.raises(CorrectionModelError, match="no case at inlet 0.1"):
        model.correct([3.4, 3.0], 0.1, flow, room.boxes(planar=True))
    again = CorrectionModel.load(model.save(tmp_path / "m.json"))
    assert again == model
    (tmp_path / "bad.json").write_text('{"schema": "smelldiff.correction_model", "version": 1}')
    with pytest.raises(CorrectionModelError, match="lacks"):
        CorrectionModel.load(tmp_path / "bad.json")


def test_graph_keeps_the_raw_estimate_and_the_gate_beside_the_corrected_goal(tmp_path):
    from smelldiff.graph.encoders import MiniLMEncoder
    from smelldiff.graph.grounding import Grounder
    from smelldiff.graph.olfactory_graph import OlfactoryGraph, load_graph
    from smelldiff.mapping.estimators import SourceEstimate
    from smelldiff.mapping.zones import Zone

    room = load_room("reference_room")
    zones = {"chlorine": [Zone("chlorine", 0, np.array([[30, 34], [30, 35]]), 0.02, 5.0, np.array([3.4, 3.0]), 3.0,
                               1.5)]}
    est = {"chlorine": [SourceEstimate("chlorine", "smoothed_peak", np.array([3.4, 3.0]), 0)]}
    gate = {"raw": [3.4, 3.0], "corrected": [2.2, 3.1], "fires": True, "l_p": 0.6, "u_p": 1.0, "l_max": 1.0,
            "u_min": 0.35, "inlet": 1.0, "ties": 2}
    encoder = MiniLMEncoder()
    graph = OlfactoryGraph.build(room, zones, est, encoder, {}, {"chlorine/0": gate})
    loaded = load_graph(graph.save(tmp_path / "g.json"))
    src = loaded.zones[0].source
    assert src.estimate == [2.2, 3.1] and src.raw == [3.4, 3.0] and src.corrected and src.gate["l_p"] == 0.6
    assert loaded.query("the swimming-pool smell", Grounder(encoder))["goal"] == [2.2, 3.1]


def test_displacement_transfer_moves_the_peak_by_the_neighbours_shift():
    from smelldiff.eval.correction.analysis import displacement_transfer

    lib_peaks = np.array([[3.0, 3.0], [3.2, 3.0], [8.0, 1.0]])
    lib_sources = np.array([[2.0, 3.0], [2.4, 3.0], [8.0, 1.0]])  # shifts (1, 0), (0.8, 0), (0, 0)
    inlets = np.array([1.0, 1.0, 1.0])
    q = np.array([[3.1, 2.9]])
    one = displacement_transfer(q, np.array([1.0]), lib_peaks, lib_sources, inlets, k=1)
    np.testing.assert_allclose(one, [[2.1, 2.9]])  # nearest is the first (a tie, broken by library order)
    two = displacement_transfer(q, np.array([1.0]), lib_peaks, lib_sources, inlets, k=2)
    np.testing.assert_allclose(two, [[2.2, 2.9]])  # not snapped to any library source
    barred = displacement_transfer(q, np.array([1.0]), lib_peaks, lib_sources, inlets, k=1,
                                   exclude=np.array([[True, False, False]]))
    np.testing.assert_allclose(barred, [[2.3, 2.9]])
