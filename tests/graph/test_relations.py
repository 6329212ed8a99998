"""Spatial relations in the scene graph: named places, zone relations, and requests that say where."""

import json

import numpy as np
import pytest

from smelldiff.cli import main
from smelldiff.graph.encoders import MiniLMEncoder
from smelldiff.graph.grounding import Grounder
from smelldiff.graph.olfactory_graph import OlfactoryGraph, load_graph
from smelldiff.graph.relations import box_distance, compass, parse_where
from smelldiff.mapping.estimators import SourceEstimate
from smelldiff.mapping.zones import Zone
from smelldiff.world.room import WorldFileError, load_room, room_from_dict


@pytest.fixture(scope="module")
def minilm():
    return MiniLMEncoder()


@pytest.fixture(scope="module")
def arena_graph(minilm):
    """The arena with two methane leaks (one beside crate_4, one by wall_1) and one chlorine leak
    beside the east outlet; the first methane zone is the weaker one."""
    room = load_room("arena")
    leaks = {"methane": [((21.0, 13.2), 2.0), ((7.6, 4.0), 5.0)], "chlorine": [((23.4, 8.0), 3.0)]}
    zones, estimates = {}, {}
    for gas, items in leaks.items():
        zones[gas], estimates[gas] = [], []
        for k, (pos, peak) in enumerate(items):
            cell = np.array([[int(pos[1] * 10), int(pos[0] * 10)]])
            zones[gas].append(Zone(gas, k, cell, 0.01, peak, np.array(pos), 1.0, 1.0))
            estimates[gas].append(SourceEstimate(gas, "source_term", np.array(pos), k))
    return OlfactoryGraph.build(room, zones, estimates, minilm)


def test_world_files_name_their_places_and_names_do_not_change_the_room_hash():
    arena = load_room("arena")
    places = arena.places()
    assert {"crate_2", "wall_1", "west_inlet", "east_outlet"} <= set(places)
    assert places["east_outlet"].kind == "outlet" and places["east_outlet"].wall == "east"
    np.testing.assert_allclose(places["east_outlet"].footprint, [[24.0, 4.0], [24.0, 12.0]])
    unnamed = room_from_dict(arena.to_dict(names=False))
    assert [b.name for b in unnamed.obstacles][:2] == ["box_1", "box_2"] and unnamed.inlets[0].name == "west_inlet"
    assert unnamed.content_hash() == arena.content_hash()
    data = arena.to_dict()
    data["obstacles"][1]["name"] = "wall_1"
    with pytest.raises(WorldFileError, match="used more than once"):
        room_from_dict(data)
    data["obstacles"][1]["name"] = "Crate Two"
    with pytest.raises(WorldFileError, match="obstacles\\[1\\].name"):
        room_from_dict(data)


def test_distances_and_directions():
    assert box_distance(np.array([0.0, 0.0]), np.array([[1.0, -1.0], [2.0, 1.0]])) == pytest.approx(1.0)
    assert box_distance(np.array([1.5, 0.5]), np.array([[1.0, -1.0], [2.0, 1.0]])) == 0.0
    assert box_distance(np.array([3.0, 4.0]), np.array([[0.0, 0.0], [0.0, 0.0]])) == pytest.approx(5.0)
    assert [compass(np.array(v)) for v in ([1, 0.5], [-2, 1], [0.2, 1], [0, -3])] == ["east", "west", "north", "south"]


def test_zones_carry_relations_that_survive_the_file(arena_graph, tmp_path):
    by_id = {z.id: z for z in arena_graph.zones}
    near_crate = by_id["methane/0"].relations
    assert near_crate["nearest_obstacle"] == "crate_4" and "crate_4" in near_crate["near"]
    assert near_crate["places"]["crate_4"] == pytest.approx(0.7, abs=1e-6)
    assert near_crate["zones"]["methane/1"]["direction"] == "west" and not near_crate["zones"]["methane/1"]["stronger"]
    assert by_id["methane/1"].relations["zones"]["methane/0"]["stronger"]
    assert by_id["chlorine/0"].relations["nearest_outlet"] == "east_outlet"
    assert by_id["chlorine/0"].relations["wall"] == "east"
    again = load_graph(arena_graph.save(tmp_path / "g.json"))
    assert again.zones[0].relations == arena_graph.zones[0].relations and set(again.places()) == set(
        load_room("arena").places())


@pytest.mark.parametrize("request_text, zone", [
    ("the methane near crate_4", "methane/0"),
    ("the natural gas leak by crate 4", "methane/0"),
    ("the methane next to wall 1", "methane/1"),
    ("the weaker methane leak", "methane/0"),
    ("the stronger natural gas", "methane/1"),
    ("the methane closest to me", "methane/1"),
    ("the methane farthest from here", "methane/0"),
    ("the methane in the west part of the room", "methane/1"),
    ("the swimming-pool smell by the east outlet", "chlorine/0"),
    ("the methane", "methane/1"),  # no place: the strongest
])
def test_a_request_that_says_where_picks_the_zone(arena_graph, minilm, request_text, zone):
    got = arena_graph.query(request_text, Grounder(minilm))
    assert got["zone"] == zone and got["accepted"] and got["goal"] is not None, got["reason"]
    assert got["relations"] == next(z.relations for z in arena_graph.zones if z.id == zone)


@pytest.mark.parametrize("request_text", ["the methane near crate_2", "the chlorine near the west inlet",
                                          "the chlorine by crate 1", "the methane by the outlet"])
def test_a_place_no_zone_of_the_gas_is_near_is_answered_as_such(arena_graph, minilm, request_text):
    got = arena_graph.query(request_text, Grounder(minilm))
    assert got["goal"] is None and not got["accepted"] and "zone is" in got["reason"], got


def test_parse_where_reads_one_place_phrase():
    places = load_room("arena").places()
    assert parse_where("the methane near crate-2", places).value == "crate_2"
    assert parse_where("gas by the east outlet", places).value == "east_outlet"  # the place's own name
    assert parse_where("gas by the south outlet", places).value == "south:outlet"
    assert parse_where("the septic tank vent", places) is None and parse_where("the van's exhaust", places) is None
    assert parse_where("gas by the air supply", places).value == ":inlet"
    assert parse_where("the north side leak", places).value == "north"
    assert parse_where("the strongest one", places).kind == "strength"
    assert parse_where("the swimming-pool smell", places) is None


def test_query_command_names_the_zone_and_its_relations(arena_graph, tmp_path, capsys):
    path = arena_graph.save(tmp_path / "arena.json")
    assert main(["query", str(path), "the methane near crate_4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["zone"] == "methane/0" and out["where"] == "crate_4"
    assert out["relations"]["nearest_obstacle"] == "crate_4"
    assert [z["zone"] for z in out["zones"]] == ["methane/1", "methane/0"]


def test_no_catalogue_request_reads_as_a_place_phrase():
    """The requests of conf/language/requests.yaml name gases, not places: none may be read as
    one in any committed room (it would take away their goal)."""
    from smelldiff.graph.request_set import all_requests
    from smelldiff.world.room import committed_worlds

    for world in committed_worlds():
        places = load_room(world).places()
        read = [(r.query, parse_where(r.query, places)) for r in all_requests()]
        assert [q for q, w in read if w is not None] == [], world
