"""The tables' one mean ± s.d. formatter."""

from smelldiff.eval.diffusion_planning import pm
from smelldiff.eval.tables import mean_sd


def test_mean_sd_formats_sample_sd_skips_none_and_marks_empty():
    assert mean_sd([1.0, 2.0, None, 3.0]) == "2.000 ± 1.000"
    assert mean_sd([0.0005235]) == "0.001 ± 0.000" and pm([0.0005235]) == "0.0005235 ± 0"
    assert pm([5.631, 5.641]) == "5.636 ± 0.00707"
    assert mean_sd([]) == mean_sd([None]) == pm([]) == "-"
