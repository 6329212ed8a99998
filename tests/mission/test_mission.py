"""The mission end to end on a tiny room: the robot reaches the named leak; several leaks of one gas
give several zones; bad leaks and requests for what is not there are answered as such."""

import json

import hydra
import numpy as np
import pytest

from smelldiff.cli import main
from smelldiff.config_files import compose_entry

OVERRIDES = ["flow=potential", "flow.speed=0.3", "sweep.spin_up=20.0", "+follower.timeout=40.0"]


@pytest.fixture(scope="module")
def world(box_world):
    return box_world


@pytest.fixture(scope="module")
def mission(world, tmp_path_factory):
    import os

    os.environ["SMELLDIFF_CACHE"] = str(tmp_path_factory.mktemp("cache"))
    return hydra.utils.instantiate(compose_entry("mission", "default", [f"world={world}", *OVERRIDES]))


def test_a_tiny_mission_reaches_the_named_leak(mission):
    leaks = [{"gas": "chlorine", "position": [0.9, 2.2]}, {"gas": "methane", "position": [3.0, 0.8]}]
    result = mission.run(leaks, "the swimming-pool smell")
    out = result.to_json()
    assert out["gas"] == "chlorine" and out["accepted"] and not out["absent"]
    assert out["source_error_m"] <= 0.3
    assert out["estimate"]["method"] == "source_term" and out["estimate"]["posterior"]["credible_radius_m"] >= 0
    ex = out["execution"]
    assert ex["reached"] and not ex["collided"] and ex["arrival_error_m"] <= 0.5
    assert {"flow", "grounding", "sweep", "inference", "graph", "query", "plan", "execute"} <= set(out["times_s"])


def test_two_leaks_of_one_gas_give_two_zones_and_the_answer_lists_both(mission):
    leaks = [{"gas": "methane", "position": [0.8, 0.8]}, {"gas": "methane", "position": [3.0, 2.3]}]
    result = mission.run(leaks, "a natural gas leak", execute=False)
    zones = [z for z in result.graph.zones if z.gas == "methane"]
    assert len(zones) == 2
    listed = result.answer["zones"]
    assert len(listed) == 2 and listed[0]["peak"] >= listed[1]["peak"]
    for truth in ([0.8, 0.8], [3.0, 2.3]):  # each leak has a zone whose source is near it
        assert min(np.linalg.norm(np.asarray(z["goal"]) - truth) for z in listed) <= 0.4


def test_a_request_for_a_gas_that_is_not_there_is_absent_with_no_goal(mission):
    result = mission.run([{"gas": "chlorine", "position": [0.9, 2.2]}], "the rotten-egg smell", execute=False)
    assert result.answer["absent"] and result.goal is None and result.plan is None
    assert result.to_json()["goal"] is None


@pytest.mark.parametrize("leak, message", [
    ({"gas": "chlorine", "position": [2.0, 1.5]}, "leaks\\[0\\] \\(chlorine\\) position .* inside an obstacle"),
    ({"gas": "chlorine", "position": [5.0, 1.5]}, "leaks\\[0\\] \\(chlorine\\) position .* outside the room"),
    ({"gas": "chlorine", "position": [1.0]}, "leaks\\[0\\] \\(chlorine\\) position must be 2 or 3"),
    ({"gas": "acetone", "position": [1.0, 1.0]}, "unknown gas 'acetone'"),
    ({"gas": "chlorine", "position": [1.0, 1.0], "rate": 0.0}, "leaks\\[0\\] \\(chlorine\\) rate must be a number in"),
    ({"gas": "chlorine", "position": [1.0, 1.0], "rate": "lots"}, "rate must be a number in \\(0, 100\\]"),
    ({"gas": "chlorine", "position": [1.0, 1.0], "rate": 1e4}, "rate must be a number in"),
])
def test_bad_leaks_are_refused_before_any_simulation(mission, leak, message):
    with pytest.raises((ValueError, KeyError), match=message):
        mission.run([leak], "the swimming-pool smell", execute=False)


def test_mission_and_locate_commands(world, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SMELLDIFF_CACHE", str(tmp_path / "cache"))
    code = main(["mission", "--world", world, "--leak", "methane", "3.0", "0.8", "--speed", "0.3",
                 "--request", "a natural gas leak", "--override", *OVERRIDES[2:], "flow=potential", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["gas"] == "methane" and out["source_error_m"] <= 0.3
    assert main(["mission", "--world", world, "--leak", "methane", "9", "9", "--request", "gas", "--json"]) == 2
    assert "outside the room" in capsys.readouterr().err
    assert main(["mission", "--world", world, "--leak", "methane", "3", "0.8", "rate=x", "--request", "gas"]) == 2
    assert "expected GAS X Y [Z] [rate=R]" in capsys.readouterr().err
    # locate: a saved sweep and flow, read back from files
    from smelldiff.dispersion.domain import DispersionDomain
    from smelldiff.dispersion.filaments import FilamentConfig
    from smelldiff.flow.backends import PotentialFlow
    from smelldiff.sensing.sweep import SweepConfig, run_sweep
    from smelldiff.world.coverage import serpentine_path
    from smelldiff.world.room import load_room

    room = load_room(world)
    flow = PotentialFlow(speed=0.3, cache=False).solve(room)
    maps, _ = run_sweep(DispersionDomain.build(room, flow), {"ethanol": np.array([[1.0, 2.0, 0.5]])},
                        serpentine_path(room, lane_spacing=0.5), SweepConfig(spin_up=20.0), FilamentConfig(), 3)
    sweep_path, flow_path = maps["ethanol"].save(tmp_path / "sweep.npz"), flow.save(tmp_path / "flow.npz")
    assert main(["locate", "--world", world, "--sweep", str(sweep_path), "--flow", str(flow_path), "--json"]) == 0
    located = json.loads(capsys.readouterr().out)
    assert located["gas"] == "ethanol" and np.linalg.norm(np.asarray(located["sources"][0]["mode"]) - [1.0, 2.0]) <= 0.3
    assert main(["locate", "--world", world, "--sweep", str(flow_path), "--flow", str(flow_path)]) == 2
    assert "flow.npz" in capsys.readouterr().err


@pytest.mark.parametrize("source", [[1.45, 1.55], [0.85, 2.25]])
def test_the_two_pass_forward_model_finds_a_noise_free_source_as_one_pass_does(world, source):
    """Readings of the forward model's own release (noise-free, along lanes): the coarse-to-fine
    localisation gives the source exactly, as the single pass over every cell does, with fewer
    back-substitutions; a second sweep keeps the model's columns (one pass: it adds none)."""
    from smelldiff.dispersion.domain import DispersionDomain
    from smelldiff.dispersion.filaments import FilamentConfig
    from smelldiff.flow.backends import PotentialFlow
    from smelldiff.mapping.source_term import SourceTermConfig, source_receptor_model
    from smelldiff.mapping.zones import ZoneConfig, extract_zones
    from smelldiff.mission.localise import LocaliseConfig, localise_gas
    from smelldiff.sensing.sweep_map import SweepMap
    from smelldiff.world import load_room

    room = load_room(world)
    domain = DispersionDomain.build(room, PotentialFlow(speed=0.3, cache=False).solve(room))
    full = source_receptor_model(domain, "ethanol", FilamentConfig(), SourceTermConfig(), cache=False)
    observed = np.zeros(full.grid.shape, dtype=bool)
    observed[2::5, 1:-1] = True
    g, _ = full.responses(np.asarray(source, dtype=float)[None], observed)
    mean = np.zeros(full.grid.shape)
    mean[observed] = 50.0 * g[1, 0]
    sweep = SweepMap("ethanol", full.grid, mean, observed.astype(np.int64))
    zones, smooth = extract_zones(sweep, ZoneConfig())
    sizes = {}
    for coarse in (1, 2):
        found, known = localise_gas(domain, sweep, zones, smooth, FilamentConfig(), SourceTermConfig(),
                                    LocaliseConfig(coarse=coarse))
        np.testing.assert_allclose(found[0][1].mode, source, atol=1e-9)
        sizes[coarse] = len(known.model.cells)
        _, again = localise_gas(domain, sweep, zones, smooth, FilamentConfig(), SourceTermConfig(),
                                LocaliseConfig(coarse=coarse), known)
        np.testing.assert_array_equal(again.model.cells[:sizes[coarse]], known.model.cells)
        np.testing.assert_array_equal(again.model.table[:sizes[coarse]], known.model.table)
        assert coarse > 1 or len(again.model.cells) == sizes[coarse]
    assert sizes[2] < sizes[1]


def test_the_second_look_goes_to_the_mode_or_over_the_credible_region():
    from types import SimpleNamespace

    from smelldiff.mission.mission import SecondLook

    post = SimpleNamespace(mode=np.array([1.0, 2.0]), radius=0.6, region=np.array([[1.0, 2.0], [1.4, 2.0]]))
    np.testing.assert_array_equal(SecondLook().points(post), [[1.0, 2.0]])
    np.testing.assert_array_equal(SecondLook(around="credible").points(post), [[1.0, 2.0], [1.0, 2.0], [1.4, 2.0]])
    assert SecondLook(when=0.6).points(post) is None  # the posterior is narrow enough: no look
    with pytest.raises(ValueError, match="second_look.around"):
        SecondLook(around="peak")
