import numpy as np
import pytest

from smelldiff.cli import main
from smelldiff.flow.backends import BuiltinFlow
from smelldiff.flow.cavity import GHIA_U, GHIA_Y, cavity_centreline, cavity_domain
from smelldiff.flow.navier_stokes import FlowSolverError, SteadyNavierStokes
from smelldiff.flow.room_flow import FlowSetupError, TurbulenceClosure, room_domain, solve_room_flow
from smelldiff.world import load_room, room_from_dict

SOLVER = (BuiltinFlow.refine, BuiltinFlow.tol, BuiltinFlow.max_newton)  # the built-in backend's defaults


def test_cavity_re100_matches_ghia():
    out = cavity_centreline(100, n=128)
    assert out["max_abs_error"] <= 0.02
    assert out["newton_residuals"][-1] < 1e-9
    np.testing.assert_allclose(out["y"], GHIA_Y)
    assert np.abs(np.array(out["u"]) - GHIA_U[100]).max() == pytest.approx(out["max_abs_error"], abs=1e-6)


def test_validate_cavity_cli(capsys):
    import json

    assert main(["validate", "cavity", "--re", "250", "--n", "32", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["re"] == 250 and out["n"] == 32 and len(out["y"]) == len(out["u"]) == 17
    assert "u_ghia" not in out  # Ghia tabulate 100, 400, 1000 here; any Re still runs


def test_non_convergence_reports_history():
    with pytest.raises(FlowSolverError, match="residual history") as err:
        SteadyNavierStokes(cavity_domain(16)).solve(nu=0.01, tol=1e-8, max_newton=1)
    assert len(err.value.history) >= 2


def room(**over):
    data = {"name": "box", "size": [4.0, 2.0, 1.0], "resolution": 0.1,
            "obstacles": [{"min": [1.6, 0.6, 0.0], "max": [2.0, 1.4, 1.0]}],
            "inlets": [{"wall": "west", "span": [0.5, 1.5]}], "outlets": [{"wall": "east", "span": [0.5, 1.5]}]}
    data.update(over)
    return room_from_dict(data)


def test_room_flow_conserves_mass_and_respects_walls():
    r = room()
    velocity, solution = solve_room_flow(r, 0.5, TurbulenceClosure(nu_t=0.01), *SOLVER)
    assert solution.history[-1] < 1e-8
    h = r.resolution
    # volume flux through every x-face column (faces with a fluid cell on a side) equals the inflow
    # (0.5 m/s x 1 m span, per m of height)
    fluid = room_domain(r, 0.5).kind == 0
    open_face = fluid[:, :-1] | fluid[:, 1:]  # face i + 1 lies between padded cells i and i + 1
    flux = (solution.u[:, 1:-1] * open_face).sum(axis=0)[1:-1] * h
    np.testing.assert_allclose(flux, 0.5 * 1.0, atol=1e-8)
    solid = np.zeros(velocity.shape[:2], dtype=bool)
    solid[6:14, 16:20] = True
    assert np.all(velocity[solid] == 0)
    assert velocity[10, 5, 0] > 0.4  # the jet
    assert np.all(np.isfinite(velocity))


@pytest.mark.parametrize(
    ("over", "speed", "match"),
    [
        ({}, 0.0, "speed must be > 0"),
        ({}, -1.0, "speed must be > 0"),
        ({"obstacles": [{"min": [0.0, 0.2, 0.0], "max": [0.4, 1.8, 1.0]}]}, 1.0, r"inlets\[0\].*no free cell"),
        ({"obstacles": [{"min": [2.0, 0.0, 0.0], "max": [2.2, 2.0, 1.0]}]}, 1.0, "seal"),
        ({"outlets": []}, 1.0, "inlet and one outlet"),
    ],
)
def test_bad_flow_setups_fail_before_solving(over, speed, match):
    with pytest.raises(FlowSetupError, match=match):
        room_domain(room(**over), speed)


def test_reference_room_wake_behind_obstacle():
    r = load_room("reference_room")
    velocity, _ = solve_room_flow(r, 1.0, TurbulenceClosure(), *SOLVER)
    # reverse flow on the centre line behind the obstacle, forward jet in front
    assert velocity[29:31, 55:80, 0].min() < -0.2
    assert velocity[29:31, 10:30, 0].min() > 0.5
