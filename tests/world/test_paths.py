import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from smelldiff.world import path_length, sample_path


def test_sampler_spacing_and_endpoint():
    path = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.52]])
    s = sample_path(path, 0.05)
    assert np.allclose(s[0], path[0]) and np.allclose(s[-1], path[-1])
    assert len(s) == 32  # arc lengths 0, 0.05, ..., 1.50 and the endpoint at 1.52
    np.testing.assert_allclose(s[:21, 0], np.arange(21) * 0.05, atol=1e-12)
    np.testing.assert_allclose(s[21:31, 1], np.arange(1, 11) * 0.05, atol=1e-12)
    assert abs(path_length(path) - 1.52) < 1e-12
    # every sample lies on the polyline
    on_first = (np.abs(s[:, 1]) < 1e-12) & (s[:, 0] <= 1 + 1e-12)
    on_second = np.abs(s[:, 0] - 1.0) < 1e-12
    assert np.all(on_first | on_second)


@given(arrays(np.float64, st.tuples(st.integers(2, 8), st.just(2)), elements=st.floats(-5, 5, allow_subnormal=False)),
       st.sampled_from([0.05, 0.1, 0.37]))
@settings(max_examples=150, deadline=None)
def test_arc_length_of_samples(path, spacing):
    s = sample_path(path, spacing)
    total = path_length(path)
    np.testing.assert_allclose(s[-1], path[-1])
    np.testing.assert_allclose(s[0], path[0])
    if total > 0:
        assert len(s) >= total / spacing
        assert np.all(np.linalg.norm(np.diff(s, axis=0), axis=1) <= spacing + 1e-9)
        assert path_length(s) <= total + 1e-9


def test_degenerate_paths():
    assert sample_path(np.array([[1.0, 2.0]])).shape == (1, 2)
    assert path_length(np.array([[1.0, 2.0]])) == 0.0
    assert sample_path(np.array([[1.0, 2.0], [1.0, 2.0]])).shape == (1, 2)
