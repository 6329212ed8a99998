"""Source-term estimation: exact recovery from its own noise-free forward model, a stated error under
sensor noise, and bad input."""

import numpy as np
import pytest

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.flow.backends import PotentialFlow
from smelldiff.mapping.joint_sources import explain_zones
from smelldiff.mapping.source_term import (
    NoEvidenceError,
    SourceModelFileError,
    SourceTermConfig,
    _log_likelihood,
    infer_source,
    load_source_model,
    source_receptor_model,
)
from smelldiff.sensing.sweep_map import SweepMap
from smelldiff.world import load_room


@pytest.fixture(scope="module")
def model(box_world):
    room = load_room(box_world)
    domain = DispersionDomain.build(room, PotentialFlow(speed=0.3, cache=False).solve(room))
    return source_receptor_model(domain, "ethanol", FilamentConfig(), SourceTermConfig(), cache=False)


def lanes(grid) -> np.ndarray:
    """Observed mask of a serpentine sweep: every fifth row of cells."""
    observed = np.zeros(grid.shape, dtype=bool)
    observed[2::5, 1:-1] = True
    return observed


def readings(model, source, observed, rate=50.0, layer=1) -> SweepMap:
    """Noise-free readings of a release at ``source`` (2,) m at the model's candidate height ``layer``."""
    g, ok = model.responses(np.asarray(source, dtype=float)[None], observed)
    assert ok[layer, 0]
    mean = np.zeros(model.grid.shape)
    mean[observed] = rate * g[layer, 0]
    return SweepMap("ethanol", model.grid, mean, observed.astype(np.int64))


@pytest.mark.parametrize("source, layer", [([0.85, 0.75], 1), ([3.05, 2.15], 0), ([1.45, 1.55], 2)])
def test_noise_free_readings_of_the_forward_model_give_the_source_exactly(model, source, layer):
    sweep = readings(model, source, lanes(model.grid), layer=layer)
    post = infer_source(sweep, model)
    np.testing.assert_allclose(post.mode, source, atol=1e-9)
    assert post.probability.sum() == pytest.approx(1.0)
    assert post.radius >= 0 and len(post.region) >= 1


def test_multiplicative_sensor_noise_keeps_the_estimate_within_a_cell_and_a_half(model):
    """Log-normal noise of sd 0.3 on every reading: over 20 draws the mode stays within 0.15 m
    (1.5 room cells) of the source in at least 18, and the credible region holds the source in at
    least 15 (nominal 90 %; readings independent here, so the likelihood is not tempered)."""
    source = np.array([0.85, 1.95])
    observed = lanes(model.grid)
    clean = readings(model, source, observed)
    rng = np.random.default_rng(0)
    close = covered = 0
    for _ in range(20):
        noisy = clean.mean * np.exp(rng.normal(0.0, 0.3, clean.mean.shape))
        post = infer_source(SweepMap("ethanol", model.grid, noisy, clean.count), model,
                            SourceTermConfig(sigma=0.3, temperature=1.0))
        close += np.linalg.norm(post.mode - source) <= 0.15
        covered += np.min(np.linalg.norm(post.region - source, axis=1)) < 1e-9
    assert close >= 18 and covered >= 15


def test_the_two_pass_rate_search_finds_the_whole_grids_minimum(model):
    """Every candidate of the room against noisy readings of one release: the two-pass search picks
    the step an exhaustive search over all of the q grid picks, for every candidate, on one thread
    and on two (the log-likelihoods agree to rounding: numpy may sum a row in another order)."""
    observed = lanes(model.grid)
    clean = readings(model, [0.85, 1.95], observed)
    y = clean.mean[observed] * np.exp(np.random.default_rng(1).normal(0.0, 0.5, int(observed.sum())))
    g = model.table[:, observed].astype(np.float64)
    config = SourceTermConfig()
    f = config.floor * y.max()
    steps = 10.0 ** np.linspace(*config.rate_decades, config.rate_steps)
    q = (y.max() / np.maximum(g.max(axis=1), 1e-300))[:, None] * steps[None, :]
    sse = np.stack([((np.log(y + f)[None, :] - np.log(q[:, k, None] * g + f)) ** 2).sum(axis=1)
                    for k in range(len(steps))], axis=1)
    best = np.argmin(sse, axis=1)
    assert len(np.unique(best)) > 5  # the minima spread over the grid: the search is tested, not one step
    for threads in (1, 2):
        ll, rate = _log_likelihood(y, g, config, threads)
        np.testing.assert_array_equal(rate, q[np.arange(len(g)), best])
        np.testing.assert_allclose(ll, -0.5 * sse[np.arange(len(g)), best] / config.sigma**2, rtol=1e-13)
    every = _log_likelihood(y, g, SourceTermConfig(rate_stride=1))  # one pass over every step
    np.testing.assert_array_equal(every[1], q[np.arange(len(g)), best])
    for bad in (0, 1.5):
        with pytest.raises(ValueError, match="rate_stride >= 1"):
            SourceTermConfig(rate_stride=bad)


def test_a_sweep_with_no_reading_is_no_evidence(model):
    empty = SweepMap("ethanol", model.grid, np.zeros(model.grid.shape), lanes(model.grid).astype(np.int64))
    with pytest.raises(NoEvidenceError, match="no reading above 0"):
        infer_source(empty, model)


def test_saved_model_round_trips_and_a_damaged_file_is_named(model, tmp_path):
    path = model.save(tmp_path / "model.npz")
    again = load_source_model(path)
    np.testing.assert_array_equal(again.table, model.table)
    np.testing.assert_array_equal(again.cells, model.cells)
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(SourceModelFileError, match="bad.npz"):
        load_source_model(bad)


def test_a_model_extended_in_steps_has_the_columns_of_one_built_at_once(model, box_world):
    """A coarse pass (every second mean-field cell) extended by the rest of a region gives the
    same candidates and the same columns as the whole region solved at once, on two threads."""
    room = load_room(box_world)
    domain = DispersionDomain.build(room, PotentialFlow(speed=0.3, cache=False).solve(room))
    region = np.zeros(model.grid.shape, dtype=bool)
    region[4:16, 6:20] = True
    config = SourceTermConfig()
    whole = source_receptor_model(domain, "ethanol", FilamentConfig(), config, region, cache=False)
    coarse = source_receptor_model(domain, "ethanol", FilamentConfig(), config, region, cache=False, lattice=2,
                                   threads=2)
    assert np.all(coarse.cells[:, 1:] % 2 == 0) and 0 < len(coarse.cells) < len(whole.cells)
    both = source_receptor_model(domain, "ethanol", FilamentConfig(), config, region, cache=False, base=coarse,
                                 threads=2)
    assert len(both.cells) == len(whole.cells)
    order = {tuple(c): i for i, c in enumerate(whole.cells)}
    rows = [order[tuple(c)] for c in both.cells]
    np.testing.assert_allclose(both.table, whole.table[rows], rtol=1e-6, atol=1e-12)
    # and they agree with the model over the whole room, column by column
    full = {tuple(c): i for i, c in enumerate(model.cells)}
    np.testing.assert_allclose(whole.table, model.table[[full[tuple(c)] for c in whole.cells]], rtol=1e-6, atol=1e-12)
    other = source_receptor_model(domain, "methane", FilamentConfig(), config, region, cache=False)
    with pytest.raises(ValueError, match="base source model is of another"):
        source_receptor_model(domain, "ethanol", FilamentConfig(), config, region, cache=False, base=other)
    with pytest.raises(ValueError, match="threads and lattice"):
        source_receptor_model(domain, "ethanol", FilamentConfig(), config, region, cache=False, lattice=0)


def test_the_whole_map_keeps_two_leaks_and_folds_a_split_plume_into_its_source(model):
    """Noise-free readings: two releases give two kept sources; one release seen as two zones (its
    source and a spurious point along its plume) keeps the source alone, and the spurious zone is
    explained by it."""
    observed = lanes(model.grid)
    a, b = np.array([0.85, 0.75]), np.array([3.05, 2.15])
    one = readings(model, a, observed)
    two = SweepMap("ethanol", model.grid, one.mean + readings(model, b, observed).mean, one.count)
    fit = explain_zones(two, model, np.array([a, b]), np.array([a, b]))
    assert fit.kept == (0, 1) and fit.explained_by == {0: 0, 1: 1}
    spurious = a + [0.6, 0.0]
    fit = explain_zones(one, model, np.array([spurious, a]), np.array([spurious, a]))
    assert fit.kept == (1,) and fit.explained_by == {0: 1, 1: 1}
    assert fit.scores[(1,)] > fit.scores[(0, 1)] > fit.scores[(0,)]
    assert explain_zones(one, model, a[None], a[None]).kept == (0,)  # one zone: nothing to choose
