"""Our A* on the MovingAI benchmark (../shared/external/movingai): the listed optimal length of a
sample of scenarios from every map, and the file readers' errors."""

from pathlib import Path

import numpy as np
import pytest

from smelldiff.planning.astar import astar_grid, grid_search
from smelldiff.planning.movingai import MovingAIFileError, octile_length, read_map, read_scenarios, spread

DATA = Path(__file__).resolve().parents[3] / "shared" / "external" / "movingai"
MAPS = sorted(DATA.glob("*.map")) if DATA.is_dir() else []


@pytest.mark.skipif(not MAPS, reason=f"the MovingAI data is not at {DATA} (../shared/external/movingai)")
@pytest.mark.parametrize("map_path", MAPS, ids=[p.stem for p in MAPS])
@pytest.mark.parametrize("search", [astar_grid, grid_search], ids=["astar", "jump_point"])
def test_astar_finds_the_listed_optimal_length(map_path, search):
    free = read_map(map_path)
    cost = np.ones(free.shape)
    scenarios = spread(read_scenarios(map_path.with_name(map_path.name + ".scen")), 8)
    assert len(scenarios) == 8 and scenarios[-1].bucket > scenarios[0].bucket
    for s in scenarios:
        cells, length, _ = search(free, cost, np.array(s.start[::-1]), np.array(s.goal[::-1]), 1.0, 1.0)
        assert length == pytest.approx(s.optimal, abs=1e-6), (s, length)
        assert octile_length(cells) == pytest.approx(length, abs=1e-9)
        assert free[cells[:, 0], cells[:, 1]].all()
        steps = np.diff(cells, axis=0)
        assert (np.abs(steps).max(axis=1) == 1).all()  # every cell of the path, one move apart


def test_the_readers_name_a_bad_file(tmp_path):
    good = tmp_path / "tiny.map"
    good.write_text("type octile\nheight 2\nwidth 3\nmap\n.@G\n...\n")
    np.testing.assert_array_equal(read_map(good), [[True, False, True], [True, True, True]])
    (tmp_path / "short.map").write_text("type octile\nheight 3\nwidth 3\nmap\n...\n")
    with pytest.raises(MovingAIFileError, match="short.map: expected 3 rows"):
        read_map(tmp_path / "short.map")
    (tmp_path / "bad.scen").write_text("version 1\n0\ttiny.map\t3\t2\t0\tzero\t2\t1\t2.0\n")
    with pytest.raises(MovingAIFileError, match="bad.scen:2"):
        read_scenarios(tmp_path / "bad.scen")
