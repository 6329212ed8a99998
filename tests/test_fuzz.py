"""Property-based fuzzing of what a user hands the command line: world YAML, graph JSON, release
metadata and the plan / query / ground arguments.

Oracle: every run either succeeds with a result that passes independent checks (a route inside
the room, valid for the robot, from the start to the goal; a goal inside the room), or exits 2
with one line naming the problem. Never a traceback (an exception out of ``main``), never a wrong
success. ``SMELLDIFF_FUZZ_EXAMPLES`` sets the examples per property (default 20; e.g. 2000 for a
longer run).
"""

import contextlib
import io
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smelldiff.cli import main

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = int(os.environ.get("SMELLDIFF_FUZZ_EXAMPLES", "20"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64), st.integers(-10**12, 10**12),
                    st.sampled_from([0, 0.1, 0.25, 1, 3, 6, 10, -1, 1e-9, 1e9]))
scalars = st.one_of(numbers, st.booleans(), st.none(), st.text(max_size=12))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                        st.dictionaries(st.text(max_size=6), inner, max_size=3)),
                      max_leaves=8)


def run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)  # an exception here is a traceback for the user: the test fails
    return code, out.getvalue(), err.getvalue()


def refused_in_one_line(code: int, err: str, command: str) -> bool:
    # a text encoder's loading bar ("Loading weights ... it/s]") is progress, not the error
    lines = [line for line in err.strip().replace("\r", "\n").splitlines() if line.strip() and "it/s]" not in line]
    return code == 2 and len(lines) == 1 and lines[0].startswith(f"smelldiff {command}: error:")


def check_route(world: str, start, goal, result: dict) -> None:
    """The independent checks of a successful plan (the room is read again, by its own loader)."""
    from smelldiff.world import PlanningMaps, load_room, path_valid

    room = load_room(world)
    maps = PlanningMaps(room)
    path = np.asarray(result["path"], dtype=float)
    assert path.ndim == 2 and path.shape[1] == 2 and np.all(np.isfinite(path)), result
    assert np.all(path >= -1e-9) and np.all(path <= room.size[:2] + 1e-9), "route leaves the room"
    assert path_valid(maps.inflated, maps.grid.resolution, path), "route through an obstacle"
    ends = ((path[0], start, result.get("start_snapped")), (path[-1], goal, result.get("goal_snapped")))
    for end, want, snapped in ends:
        if not snapped:
            assert np.linalg.norm(end - np.asarray(want, dtype=float)) < 1e-6, "route does not end where asked"


def mutated_world(base: dict, data) -> dict:
    world = dict(base)
    for _ in range(data.draw(st.integers(1, 3))):
        key = data.draw(st.sampled_from(sorted(base) + ["extra"]))
        choice = data.draw(st.integers(0, 3))
        if choice == 0:
            world[key] = data.draw(values)
        elif choice == 1:
            world.pop(key, None)
        elif key in ("obstacles", "inlets", "outlets") and isinstance(world.get(key), list) and world[key] and all(
                isinstance(e, dict) for e in world[key]):
            entries = [dict(e) for e in world[key]]
            i = data.draw(st.integers(0, len(entries) - 1))
            entries[i][data.draw(st.sampled_from(sorted(entries[i]) + ["name"]))] = data.draw(values)
            world[key] = entries
        else:
            world[key] = data.draw(st.lists(numbers, min_size=0, max_size=4))
    return world


@FUZZ
@given(data=st.data())
def test_plan_on_fuzzed_worlds(tmp_path, data):
    base = yaml.safe_load((ROOT / "conf" / "world" / "planning_map.yaml").read_text())
    world = mutated_world(base, data)
    path = tmp_path / "world.yaml"
    text = yaml.safe_dump(world)
    if data.draw(st.booleans()):  # a file cut short
        text = text[: data.draw(st.integers(0, 400))]
    path.write_text(text)
    start = [data.draw(st.sampled_from(["1", "1.0", "0.5", "-1", "nan", "1e9"])) for _ in range(2)]
    goal = [data.draw(st.sampled_from(["9", "5", "8.5", "3", "inf", "x"])) for _ in range(2)]
    argv = ["plan", "--world", str(path), "--start", *start, "--goal", *goal, "--json"]
    try:
        code, out, err = run(argv)
    except SystemExit as exit_:  # argparse refuses a non-number in one line and exits 2
        assert exit_.code == 2
        return
    if code == 0:
        result = json.loads(out)
        if result["success"]:
            check_route(str(path), [float(v) for v in start], [float(v) for v in goal], result)
    else:
        assert refused_in_one_line(code, err, "plan"), (argv, err)


@pytest.fixture(scope="module")
def graph_file(tmp_path_factory):
    from smelldiff.graph.encoders import MiniLMEncoder
    from tests.graph.test_language import small_graph

    path = tmp_path_factory.mktemp("graph") / "g.json"
    small_graph(MiniLMEncoder()).save(path)
    return path


def mutate_json(value, data, depth=0):
    """One random change somewhere in a JSON document."""
    if isinstance(value, dict) and value and depth < 4:
        key = data.draw(st.sampled_from(sorted(value)))
        action = data.draw(st.integers(0, 2))
        out = dict(value)
        if action == 0:
            out[key] = mutate_json(value[key], data, depth + 1)
        elif action == 1:
            out.pop(key)
        else:
            out[key] = data.draw(values)
        return out
    if isinstance(value, list) and value and depth < 5:
        i = data.draw(st.integers(0, len(value) - 1))
        return value[:i] + [mutate_json(value[i], data, depth + 1)] + value[i + 1:]
    return data.draw(values)


@FUZZ
@given(data=st.data())
def test_query_on_fuzzed_graphs(graph_file, tmp_path, data):
    doc = json.loads(graph_file.read_text())
    bad = mutate_json(doc, data)
    path = tmp_path / "g.json"
    path.write_text(json.dumps(bad, allow_nan=True))
    text = data.draw(st.sampled_from(["the swimming-pool smell", "methane", "where is the chlorine", "", "🙂" * 3]))
    code, out, err = run(["query", str(path), text, "--json"])
    if code == 0:
        answer = json.loads(out)
        if answer["goal"] is not None:
            size = bad["environment"]["size"]
            assert all(math.isfinite(g) and 0 <= g <= s for g, s in zip(answer["goal"], size, strict=False)), answer
    else:
        assert refused_in_one_line(code, err, "query"), err


@settings(FUZZ, max_examples=max(1, EXAMPLES // 2))  # each run builds the grounder's command afresh
@given(text=st.text(max_size=200), grounding=st.sampled_from(["default", "paper", "../encoder/minilm", "x"]))
def test_ground_on_fuzzed_requests(text, grounding):
    try:
        code, out, err = run(["ground", text, "--grounding", grounding, "--json"])
    except SystemExit as exit_:  # argparse: a request that reads as an option
        assert exit_.code == 2
        return
    if code == 0:
        (answer,) = json.loads(out) if isinstance(json.loads(out), list) else [json.loads(out)]
        assert answer["gas"] is None or isinstance(answer["gas"], str)
    else:
        assert refused_in_one_line(code, err, "ground"), err


@pytest.fixture(scope="module")
def release(tmp_path_factory):
    import torch

    from smelldiff.diffusion.models import V1
    from smelldiff.diffusion.release import save_release

    folder = tmp_path_factory.mktemp("release") / "v1"
    torch.manual_seed(0)
    save_release(folder, V1().eval(), "v1", {}, {"diffusion_steps": 64, "beta_start": 1e-4, "beta_end": 0.02,
                                                 "map_size": [60, 100]})
    return folder


@FUZZ
@given(data=st.data())
def test_diffusion_plan_on_fuzzed_release_metadata(release, tmp_path, data):
    import shutil

    folder = tmp_path / "rel"
    shutil.rmtree(folder, ignore_errors=True)
    shutil.copytree(release, folder)
    meta = json.loads((folder / "metadata.json").read_text())
    (folder / "metadata.json").write_text(json.dumps(mutate_json(meta, data), allow_nan=True))
    extra = data.draw(st.sampled_from([[], ["--samples", "2"], ["--ddim-steps", "4"], ["--eta", "0.5"]]))
    argv = ["plan", "--world", "planning_map", "--start", "1", "1", "--goal", "9", "5", "--planner", "diffusion",
            "--model", str(folder), "--samples", "2", "--ddim-steps", "8", *extra, "--json"]
    code, out, err = run(argv)
    if code in (0, 1) and out.strip():  # a plan that ran: 0 success, 1 a failure its JSON names
        result = json.loads(out)
        assert result["success"] == (code == 0), result
        if result["success"]:
            check_route("planning_map", [1.0, 1.0], [9.0, 5.0], result)
        else:
            assert result["reason"], result
    else:
        assert refused_in_one_line(code, err, "plan"), err
