import shutil

import numpy as np
import pytest

from smelldiff.flow.openfoam import OpenFOAMError, OpenFOAMSettings, _run, solve_openfoam
from smelldiff.world import room_from_dict

needs_openfoam = pytest.mark.skipif(shutil.which("simpleFoam") is None,
                                    reason="OpenFOAM not installed (.ci/run installs Debian's openfoam)")

TINY = {"name": "tiny", "size": [3.0, 1.5, 0.5], "resolution": 0.1,
        "obstacles": [{"min": [1.2, 0.5, 0.0], "max": [1.6, 1.0, 0.5]}],
        "inlets": [{"wall": "west", "span": [0.5, 1.0]}], "outlets": [{"wall": "east", "span": [0.5, 1.0]}]}


@needs_openfoam
def test_openfoam_backend_on_a_tiny_room(tmp_path):
    room = room_from_dict(TINY)
    velocity, info = solve_openfoam(room, 0.5, OpenFOAMSettings(max_iterations=2000), keep_case=tmp_path / "case")
    assert info["converged"] and info["max_resample_distance"] < 1e-9
    assert velocity.shape == (15, 30, 2)
    assert np.all(velocity[5:10, 12:16] == 0)  # obstacle cells
    # mass: u summed over a clear cross-section carries the inflow (0.5 m/s x 0.5 m span)
    assert velocity[:, 24, 0].sum() * 0.1 == pytest.approx(0.5 * 0.5, rel=0.03)
    assert (tmp_path / "case" / "log.simpleFoam").exists()


@needs_openfoam
def test_failed_mesh_reports_log_tail(tmp_path):
    (tmp_path / "system").mkdir()
    with pytest.raises(OpenFOAMError, match="blockMesh failed.*log tail"):
        _run(["blockMesh"], tmp_path, "log.blockMesh")


def test_missing_openfoam_is_a_clear_error(monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(OpenFOAMError, match="not on PATH"):
        solve_openfoam(room_from_dict(TINY), 0.5)
