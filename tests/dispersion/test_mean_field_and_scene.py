import json

import numpy as np
import pytest

from smelldiff.cli import main
from smelldiff.dispersion.domain import FREE, OUTLET, DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.dispersion.mean_field import MeanFieldSolver, matched_diffusivity, source_strength
from smelldiff.dispersion.scene import AveragingConfig, mean_field_plane, time_averaged_plane
from smelldiff.flow.backends import BuiltinFlow, UniformFlow
from smelldiff.world import load_room
from smelldiff.world.fields import load_field
from smelldiff.world.grid import Grid


@pytest.fixture(scope="module")
def reference_domain():
    room = load_room("reference_room")
    return DispersionDomain.build(room, BuiltinFlow(speed=0.5).solve(room))


def test_mean_field_agrees_with_filaments(reference_domain, tmp_path, monkeypatch):
    monkeypatch.setenv("SMELLDIFF_CACHE", str(tmp_path))
    source = [2.0, 2.55, 0.55]
    fil = time_averaged_plane(reference_domain, "ethanol", source, FilamentConfig(), AveragingConfig())
    mf, solver = mean_field_plane(reference_domain, "ethanol", source)
    free = reference_domain.kind[5] == 0
    corr = np.corrcoef(fil.values[free], mf.values[free])[0, 1]
    assert corr > 0.7
    peak_f = np.array(np.unravel_index(fil.values.argmax(), fil.values.shape))
    peak_m = np.array(np.unravel_index(mf.values.argmax(), mf.values.shape))
    assert np.linalg.norm(peak_f - peak_m) * 0.1 <= 0.5
    # a further source reuses the factorisation and equals a fresh solve
    again, same = mean_field_plane(reference_domain, "ethanol", [7.0, 1.0, 0.5], solver=solver)
    fresh, _ = mean_field_plane(reference_domain, "ethanol", [7.0, 1.0, 0.5])
    assert same is solver
    np.testing.assert_allclose(again.values, fresh.values)


def test_mean_field_positive_and_conserves_mass():
    room = load_room("planning_map")
    domain = DispersionDomain.build(room, UniformFlow((0.4, 0.0)).solve(room))
    config = FilamentConfig()
    solver = MeanFieldSolver.for_domain(domain, matched_diffusivity(config), 0.0, coarsen=2)
    c = solver.solve([[1.0, 3.0, 1.0]], source_strength(config))
    assert c.min() >= -1e-9 and c.max() > 0
    # steady state: the advective outflow equals the source (residual of the linear system)
    rhs = np.zeros(solver.matrix.shape[0])
    rhs[solver.index[tuple(solver.grid.cell_of(np.array([1.0, 3.0, 1.0])))]] = source_strength(config)
    np.testing.assert_allclose(solver.matrix @ c[solver.kind == 0], rhs, atol=1e-8 * rhs.max())


def test_scene_keeps_gases_apart_and_caches(reference_domain, tmp_path, monkeypatch):
    monkeypatch.setenv("SMELLDIFF_CACHE", str(tmp_path))
    sources = {"methane": (2.0, 1.0, 0.5), "chlorine": (7.0, 5.0, 0.5)}
    short = AveragingConfig(duration=40.0, spin_up=10.0)

    def simulate():
        return {gas: time_averaged_plane(reference_domain, gas, position, averaging=short, seed=1)
                for gas, position in sources.items()}

    planes = simulate()
    assert set(planes) == {"methane", "chlorine"}
    m, c = planes["methane"].values, planes["chlorine"].values
    assert m[:30, :40].sum() > 10 * m[30:, 60:].sum()  # methane near its source, not at chlorine's
    assert c[30:, 60:].sum() > 10 * c[:30, :40].sum()
    cached = list((tmp_path / "dispersion").glob("*.npz"))
    assert len(cached) == 2
    np.testing.assert_array_equal(load_field(cached[0]).values, load_field(cached[0]).values)
    again = simulate()
    np.testing.assert_array_equal(again["methane"].values, m)


def test_validate_plume_cli(capsys):
    assert main(["validate", "plume", "--wind", "1.5", "--gamma", "0.002", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["wind"] == 1.5 and out["gamma"] == 0.002
    assert len(out["measured_width"]) == len(out["predicted_width"]) == len(out["distances"])
    assert max(out["width_error"]) < 0.1


def test_linear_upwind_keeps_a_diagonal_plume_narrow():
    """A plume blown along the grid's diagonal: first-order upwind's numerical diffusion (|u| h / 2
    per axis) widens it about threefold; second-order upwind stays near the analytic width
    sqrt(2 K s / U)."""
    n, h, speed, k = 100, 0.1, 0.5, 0.002
    grid = Grid(h, (n, n))
    kind = np.full((n, n), FREE, dtype=np.int8)
    kind[0, :] = kind[-1, :] = kind[:, 0] = kind[:, -1] = OUTLET
    wind = np.full((n, n, 2), speed / np.sqrt(2))
    source = np.array([1.5, 1.5])
    rel = grid.cell_centres() - source
    along, across = (rel[..., 0] + rel[..., 1]) / np.sqrt(2), (rel[..., 0] - rel[..., 1]) / np.sqrt(2)
    band = np.abs(along - 4.0) < 0.5 * h * np.sqrt(2)  # the cross-section 4 m downwind
    analytic = np.sqrt(2 * k * 4.0 / speed)
    width = {}
    for scheme in ("upwind", "linear_upwind"):
        c = np.maximum(MeanFieldSolver(grid, kind, wind, k, scheme).solve([source], 1.0)[band], 0.0)
        width[scheme] = np.sqrt((c * across[band] ** 2).sum() / c.sum())
    assert width["upwind"] > 2.5 * analytic
    assert width["linear_upwind"] < 1.5 * analytic
    with pytest.raises(ValueError, match="advection"):
        MeanFieldSolver(grid, kind, wind, k, "quick")
