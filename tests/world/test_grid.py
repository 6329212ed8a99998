import numpy as np
import pytest

from smelldiff.world import Grid, sample_linear


def test_for_extent_and_centres():
    g = Grid.for_extent((10.0, 6.0), 0.1)
    assert g.shape == (60, 100)
    np.testing.assert_allclose(g.extent, [10.0, 6.0])
    centres = g.cell_centres()
    assert centres.shape == (60, 100, 2)
    np.testing.assert_allclose(centres[2, 5], [0.55, 0.25])
    with pytest.raises(ValueError, match="does not divide"):
        Grid.for_extent((10.05, 6.0), 0.1)


def test_cell_of_centre_round_trip():
    g = Grid.for_extent((3.0, 2.0, 1.0), 0.1)
    idx = np.array([[0, 0, 0], [9, 19, 29], [4, 7, 11]])
    np.testing.assert_array_equal(g.cell_of(g.centre_of(idx)), idx)
    # the far boundary maps into the last cell
    np.testing.assert_array_equal(g.cell_of(np.array([3.0, 2.0, 1.0])), [9, 19, 29])
    assert g.inside(np.array([3.0, 2.0, 1.0]))
    assert not g.inside(np.array([3.01, 1.0, 0.5]))


def test_linear_sampling_is_exact_on_linear_fields():
    g = Grid.for_extent((2.0, 1.0, 0.5), 0.1)
    c = g.cell_centres()
    field = 2.0 * c[..., 0] - 3.0 * c[..., 1] + 0.5 * c[..., 2]
    rng = np.random.default_rng(0)
    pts = rng.uniform([0.05, 0.05, 0.05], [1.95, 0.95, 0.45], size=(200, 3))
    np.testing.assert_allclose(sample_linear(field, g, pts), 2 * pts[:, 0] - 3 * pts[:, 1] + 0.5 * pts[:, 2])
    vec = np.stack([field, -field], axis=-1)
    out = sample_linear(vec, g, pts)
    assert out.shape == (200, 2)
    np.testing.assert_allclose(out[:, 1], -out[:, 0])
    g2 = g.planar()
    np.testing.assert_allclose(
        sample_linear(field[0], g2, pts[:, :2]), 2 * pts[:, 0] - 3 * pts[:, 1] + 0.5 * 0.05
    )
