"""Field files: a header whose resolution is not a finite number > 0 is refused by name, in the
loader and on the command line (before, NaN passed the grid check)."""

import numpy as np
import pytest

from smelldiff.cli import main
from smelldiff.versioned_files import write_npz
from smelldiff.world import Grid, PlanningMaps, load_room
from smelldiff.world.fields import FIELD_FORMAT, FIELD_VERSION, FieldFileError, GridField, load_field


@pytest.mark.parametrize("resolution", [float("nan"), float("inf"), 0.0, -0.1, "0.1", True, None])
def test_a_field_header_resolution_that_is_not_a_finite_positive_number_is_refused(tmp_path, capsys, resolution):
    maps = PlanningMaps(load_room("planning_map"))
    good = GridField(np.zeros(maps.grid.shape), Grid(maps.grid.resolution, maps.grid.shape), "concentration", "ppm")
    np.testing.assert_array_equal(load_field(good.save(tmp_path / "good.npz")).values, good.values)
    header = {"format": FIELD_FORMAT, "version": FIELD_VERSION, "quantity": "concentration", "units": "ppm",
              "resolution": resolution, "shape": list(maps.grid.shape), "meta": {}}
    bad = write_npz(tmp_path / "bad.npz", {"values": good.values}, header)
    with pytest.raises(FieldFileError, match="bad.npz: header resolution must be a finite number > 0 m"):
        load_field(bad)
    code = main(["plan", "--world", "planning_map", "--start", "1", "1", "--goal", "9", "5", "--field", str(bad)])
    err = capsys.readouterr().err
    assert code == 2 and "header resolution must be a finite number > 0 m" in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
