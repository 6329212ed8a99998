"""Linear interpolation: one field at a time, or many through one sparse operator."""

import numpy as np
import pytest

from smelldiff.world.grid import Grid
from smelldiff.world.interpolation import linear_operator, sample_linear


@pytest.mark.parametrize("shape", [(7, 9), (4, 7, 9)])
def test_the_linear_operator_samples_as_sample_linear_does(shape):
    """One sparse operator gives the same values as interpolating each field, also for points
    beyond the outer cell centres (edge values)."""
    grid = Grid(0.2, shape)
    rng = np.random.default_rng(3)
    fields = rng.normal(size=(5,) + shape)
    extent = np.asarray(shape[::-1]) * 0.2
    points = rng.uniform(-0.1, 1.0, size=(40, len(shape))) * (extent + 0.2)
    op = linear_operator(grid, points)
    assert op.shape == (40, int(np.prod(shape)))
    np.testing.assert_allclose(np.asarray(op.sum(axis=1)).ravel(), 1.0)
    for f in fields:
        np.testing.assert_allclose(op @ f.ravel(), sample_linear(f, grid, points), rtol=1e-12, atol=1e-12)
