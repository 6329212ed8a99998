import json

import numpy as np
import pytest

from smelldiff.cli import main
from smelldiff.graph.encoders import CLIPEncoder, EncoderError, MiniLMEncoder
from smelldiff.graph.grounding import AIR, language_config, named_gases, probe_scorer
from smelldiff.graph.olfactory_graph import (
    EncoderMismatchError,
    GraphFileError,
    OlfactoryGraph,
    load_graph,
)
from smelldiff.mapping.estimators import SourceEstimate
from smelldiff.mapping.zones import Zone
from smelldiff.world import load_room


@pytest.fixture(scope="module")
def minilm():
    return MiniLMEncoder()


@pytest.fixture(scope="module")
def clip_random():
    return CLIPEncoder(pretrained=None, allow_random_weights=True)


def test_minilm_unit_vectors_and_cache(minilm):
    e = minilm.encode(["chlorine", "the swimming-pool smell", "chlorine"])
    assert e.shape == (3, 384) and e.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(e, axis=1), 1.0, rtol=1e-5)
    np.testing.assert_array_equal(e[0], e[2])
    assert len(minilm._cache) >= 2


def test_clip_needs_a_checkpoint_and_loads_a_local_one(tmp_path, clip_random):
    import torch

    with pytest.raises(EncoderError, match="needs a local checkpoint"):
        CLIPEncoder()
    with pytest.raises(EncoderError, match="does not exist"):
        CLIPEncoder(pretrained=str(tmp_path / "missing.pt"))
    e = clip_random.encode(["methane", "air"])
    assert e.shape == (2, 512)
    path = tmp_path / "clip.pt"
    torch.save(clip_random.model.state_dict(), path)
    loaded = CLIPEncoder(pretrained=str(path))
    np.testing.assert_allclose(loaded.encode(["methane", "air"]), e, atol=1e-5)


def test_nnn_is_candidate_specific_and_air_contrast_keeps_ranking(minilm):
    plain = probe_scorer(minilm, "enriched", nnn=False)
    nnn = probe_scorer(minilm, "enriched", nnn=True, nnn_k=12)
    probes = minilm.encode(language_config()["reference_probes"])
    sims = probes @ plain.matrix.T
    np.testing.assert_allclose(nnn.bias, np.sort(sims, axis=0)[-12:].mean(0), rtol=1e-6)
    assert np.ptp(nnn.bias) > 0  # differs per candidate: it can change the winner
    q = ["the swimming-pool smell", "balloon filling", "kitchen stove"]
    s = plain.scores(q)
    air = s[:, plain.names.index(AIR)][:, None]
    np.testing.assert_array_equal(np.argsort(-s, axis=1), np.argsort(-(s - air), axis=1))


def test_symbolic_gas_vocabulary():
    assert named_gases("smells like petrol") == ["gasoline_vapor"]
    assert named_gases("an H2S alarm near the sewer gas") == ["hydrogen_sulfide"]
    assert set(named_gases("carbon monoxide and chlorine")) == {"carbon_monoxide", "chlorine"}
    assert named_gases("the swimming-pool smell") == []


def small_graph(encoder):
    room = load_room("reference_room")
    zones, estimates = {}, {}
    for k, (gas, pos) in enumerate({"methane": (7.0, 1.2), "chlorine": (2.0, 4.8)}.items()):
        cells = np.array([[12 + k, 70], [12 + k, 71]])
        zones[gas] = [Zone(gas, 0, cells, 0.02, 5.0, np.array(pos), 3.0, 1.5)]
        estimates[gas] = SourceEstimate(gas, "smoothed_peak", np.array(pos), 0)
    return OlfactoryGraph.build(room, zones, estimates, encoder, {"test": True})


def test_graph_round_trip_queries_and_errors(tmp_path, minilm, clip_random):
    g = small_graph(minilm)
    path = g.save(tmp_path / "g.json")
    again = load_graph(path)
    assert again.to_json() == g.to_json()
    assert json.loads(path.read_text()) == json.loads(again.save(tmp_path / "g2.json").read_text())
    hit = again.query("the swimming-pool smell", minilm)
    assert hit["gas"] == "chlorine" and hit["goal"] == [2.0, 4.8] and not hit["absent"] and hit["accepted"]
    absent = again.query("take me to the ammonia leak", minilm)
    assert absent["absent"] and absent["gas"] == "ammonia" and absent["goal"] is None
    named = again.query("where is the methane", minilm)
    assert named["gas"] == "methane" and named["goal"] == [7.0, 1.2]
    with pytest.raises(EncoderMismatchError, match="minilm"):
        again.query("methane", clip_random)
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(GraphFileError, match="not valid JSON"):
        load_graph(tmp_path / "bad.json")
    data = g.to_json()
    data["zones"][0]["embedding"] = data["zones"][0]["embedding"][:10]
    (tmp_path / "short.json").write_text(json.dumps(data))
    with pytest.raises(GraphFileError, match="embedding has 10 values"):
        load_graph(tmp_path / "short.json")
    data = g.to_json() | {"version": 99}
    (tmp_path / "v.json").write_text(json.dumps(data))
    with pytest.raises(GraphFileError, match="version 99"):
        load_graph(tmp_path / "v.json")


def test_query_and_ground_cli(tmp_path, minilm, capsys):
    path = small_graph(minilm).save(tmp_path / "g.json")
    assert main(["query", str(path), "the swimming-pool smell", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"gas", "zone", "goal", "score", "absent"} <= set(out) and out["gas"] == "chlorine"
    assert main(["ground", "balloon filling", "kitchen stove", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [o["query"] for o in out] == ["balloon filling", "kitchen stove"]
    assert len(out[0]["ranking"]) == 9 and {r["gas"] for r in out[0]["ranking"]} >= {"helium", "air"}
