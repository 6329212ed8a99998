"""GADEN's own simulations read as our types, the plume-agreement measures, and the suite on one case."""

from pathlib import Path

import numpy as np
import pytest

from smelldiff.dispersion.domain import FREE, OUTLET, DispersionDomain
from smelldiff.dispersion.gaden_case import GadenCaseError, load_gaden_case, occupied_boxes
from smelldiff.dispersion.plume_agreement import agreement, noise_floor, plume_moments
from tests.suite_runs import run_eval, table_rows

ROOT = Path(__file__).resolve().parents[2]
GADEN = ROOT.parent / "shared" / "external" / "gaden"
needs_gaden = pytest.mark.skipif(not (GADEN / "gaden_corridor_1.npz").is_file(),
                                 reason=f"GADEN's reference simulations are not here ({GADEN})")


def test_agreement_measures_on_fields_we_know():
    y, x = np.mgrid[0:40, 0:100]
    plume = np.exp(-((x - 50) ** 2 / 200.0 + (y - 20) ** 2 / 20.0))
    same = agreement(3.0 * plume, plume, 0.1)  # scale-free: a stronger release is the same plume
    assert same["pearson_r"] > 0.999999 and same["centroid_offset_m"] < 1e-9 and same["profile_r"] > 0.999999
    assert abs(same["spread_x_ratio"] - 1) < 1e-9 and abs(same["peak_ratio"] - 3) < 1e-9
    moved = agreement(np.roll(plume, 5, axis=1), plume, 0.1)
    assert abs(moved["centroid_offset_m"] - 0.5) < 1e-3 and moved["pearson_r"] < 0.95  # the tails are cut
    m = plume_moments(plume, 0.1)
    assert np.allclose(m["centroid"], [5.05, 2.05]) and abs(m["spread_x"] - 1.0) < 1e-3  # sd 10 cells
    assert noise_floor(np.stack([plume] * 4), 0.1)["pearson_r"] > 0.999999
    with pytest.raises(ValueError, match="no mass"):
        plume_moments(np.zeros((3, 3)), 0.1)


def test_boxes_cover_exactly_the_occupied_cells():
    rng = np.random.default_rng(0)
    occupied = rng.random((12, 20)) < 0.3
    boxes = occupied_boxes(occupied, 0.1, 1.0)
    covered = np.zeros_like(occupied, dtype=int)
    for b in boxes:
        (x0, y0), (x1, y1) = np.round(b.footprint() / 0.1).astype(int)
        covered[y0:y1, x0:x1] += 1
    np.testing.assert_array_equal(covered, occupied.astype(int))  # every cell once, no free cell


@needs_gaden
def test_a_gaden_case_reads_as_a_room_a_flow_and_a_source():
    case = load_gaden_case(GADEN / "gaden_corridor_1.npz")
    assert case.name == "corridor_1" and case.gas == "ethanol" and case.snapshots.shape == (50, 50, 150)
    np.testing.assert_allclose(case.source, [2.5, 0.5, 0.15])  # GADEN's z = 0.05 m, one cell up
    domain = DispersionDomain.build(case.room, case.flow)
    layer = domain.kind[int(case.plane_z / case.room.resolution)]
    still = np.linalg.norm(case.flow.velocity, axis=-1) == 0
    # the PGM flipped: its free cells are where GADEN's wind blows (all but the openings' cells)
    assert np.mean((layer == FREE) == ~still) > 0.99
    assert case.mean[~case.flow.fluid].max() == 0.0  # GADEN puts no gas inside the obstacles as we read them
    assert {o.wall for o in case.room.outlets} == {"south", "east"} and (domain.kind == OUTLET).any()
    domain.check_point(case.source)
    with pytest.raises(GadenCaseError, match="does not exist"):
        load_gaden_case(GADEN / "no_such_case.npz")


@needs_gaden
def test_gaden_suite_on_one_case(tmp_path):
    out = tmp_path / "gaden"
    run_eval("gaden_agreement", out, f"suite.cases=[{GADEN / 'gaden_corridor_1.npz'}]", "suite.fit.gamma=[1.0e-3]",
             "suite.fit.noise_std=[0.01]", "suite.averaging.duration=180.0", "suite.averaging.spin_up=60.0")
    rows = table_rows(out / "table.csv")
    assert [r["model"].split(",")[0] for r in rows] == ["GADEN first 25 vs last 25 snapshots (noise floor)", "ours",
                                                         "ours"]
    assert float(rows[2]["pearson r"]) > 0.85 and float(rows[0]["pearson r"]) > 0.95
    (case,) = table_rows(out / "per_case.csv")
    assert float(case["inference error (m)"]) < 1.0 and case["zones"] != "0"
    assert (out / "corridor_1_fields.png").exists() and (out / "corridor_1_profiles.png").exists()


def test_gaden_suite_without_the_data_says_so(tmp_path):
    out = tmp_path / "none"
    run_eval("gaden_agreement", out, f"suite.cases=[{tmp_path / 'absent.npz'}]")
    assert "skipped: none of the GADEN case archives" in (out / "skipped.md").read_text()
