import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from smelldiff.world import path_segment_validity, path_valid, segment_valid
from smelldiff.world.segments import EPS, _columns, _rows_in_column


def segment_cells(shape: tuple[int, int], resolution: float, start, end) -> set[tuple[int, int]]:
    """The ``(iy, ix)`` cells of a grid of ``shape`` whose closed squares the segment meets, by the
    column walk that :func:`segment_valid` runs."""
    ny, nx = shape
    (x0, y0), (x1, y1) = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    r = float(resolution)
    cells = set()
    ix_lo, ix_hi = _columns(nx, r, x0, x1, EPS)
    for ix in range(ix_lo, ix_hi + 1):
        iy_lo, iy_hi = _rows_in_column(ix, ny, r, x0, y0, x1, y1, EPS)
        cells.update((iy, ix) for iy in range(iy_lo, iy_hi + 1))
    return cells


def segment_meets_square(p, q, lo, hi):
    """Liang-Barsky clip of segment p->q against the closed box [lo, hi]."""
    t0, t1 = 0.0, 1.0
    d = q - p
    for a in range(2):
        if d[a] == 0:
            if p[a] < lo[a] or p[a] > hi[a]:
                return False
            continue
        with np.errstate(over="ignore"):  # a tiny d[a] gives +-inf, which clips correctly
            ta, tb = (lo[a] - p[a]) / d[a], (hi[a] - p[a]) / d[a]
        ta, tb = min(ta, tb), max(ta, tb)
        t0, t1 = max(t0, ta), min(t1, tb)
        if t0 > t1:
            return False
    return True


def point_segment_distance(x, p, q):
    d = q - p
    denom = d @ d
    t = 0.0 if denom == 0 else np.clip((x - p) @ d / denom, 0, 1)
    return np.linalg.norm(p + t * d - x)


def segment_square_distance(p, q, lo, hi):
    if segment_meets_square(p, q, lo, hi):
        return 0.0
    corners = [np.array([x, y]) for x in (lo[0], hi[0]) for y in (lo[1], hi[1])]
    to_box = [np.linalg.norm(np.clip(e, lo, hi) - e) for e in (p, q)]
    return min(to_box + [point_segment_distance(c, p, q) for c in corners])


@st.composite
def scenes(draw):
    r = draw(st.sampled_from([0.1, 0.25, 1.0]))
    ny, nx = draw(st.integers(1, 8)), draw(st.integers(1, 8))
    occ = draw(arrays(np.bool_, (ny, nx), elements=st.booleans()))
    w, h = nx * r, ny * r

    def coord(n, length):
        # half-cell lattice points hit cell corners and edges exactly; floats hit the rest
        lattice = st.integers(0, 2 * n).map(lambda k: k * r / 2)
        return st.one_of(st.floats(0, length, allow_nan=False, allow_subnormal=False), lattice)

    p = np.array([draw(coord(nx, w)), draw(coord(ny, h))])
    q = np.array([draw(coord(nx, w)), draw(coord(ny, h))])
    return occ, r, p, q


@given(scenes())
@settings(max_examples=600, deadline=None)
def test_checker_agrees_with_exact_closed_square_test(scene):
    occ, r, p, q = scene
    squares = [(np.array([ix * r, iy * r]), np.array([(ix + 1) * r, (iy + 1) * r])) for iy, ix in np.argwhere(occ)]
    touches = any(segment_meets_square(p, q, lo, hi) for lo, hi in squares)
    valid = segment_valid(occ, r, p, q)
    if touches:
        assert not valid, "checker accepted a segment that touches an occupied cell"
    elif not valid:
        gap = min(segment_square_distance(p, q, lo, hi) for lo, hi in squares)
        assert gap < 1e-9, f"checker rejected a segment {gap} m from every occupied cell"


@given(scenes())
@settings(max_examples=300, deadline=None)
def test_visited_cells_are_the_supercover(scene):
    occ, r, p, q = scene
    ny, nx = occ.shape
    exact = {(iy, ix) for iy in range(ny) for ix in range(nx)
             if segment_meets_square(p, q, np.array([ix * r, iy * r]), np.array([(ix + 1) * r, (iy + 1) * r]))}
    visited = segment_cells(occ.shape, r, p, q)
    assert exact <= visited
    for iy, ix in visited - exact:
        lo, hi = np.array([ix * r, iy * r]), np.array([(ix + 1) * r, (iy + 1) * r])
        assert segment_square_distance(p, q, lo, hi) < 1e-9


def test_corner_passage_checks_both_side_cells():
    occ = np.zeros((2, 2), dtype=bool)
    occ[0, 1] = True  # lower-right; the diagonal from lower-left to upper-right only grazes its corner
    assert not segment_valid(occ, 1.0, [0.5, 0.5], [1.5, 1.5])
    occ[:] = False
    assert segment_valid(occ, 1.0, [0.5, 0.5], [1.5, 1.5])


def test_shallow_segment_that_bresenham_would_miss():
    occ = np.zeros((3, 10), dtype=bool)
    occ[1, 4] = True
    # y rises from 0.5 to 1.05 over 10 cells; it enters row 1 at x ~ 9.1 but also clips (1, 4)?
    assert segment_valid(occ, 1.0, [0.5, 0.5], [9.5, 1.05])
    # a segment that crosses the corner region of (1, 4) by a sliver
    assert not segment_valid(occ, 1.0, [0.5, 0.5], [9.5, 1.9])


def test_leaving_the_grid_is_invalid_and_paths():
    occ = np.zeros((5, 5), dtype=bool)
    assert not segment_valid(occ, 1.0, [0.5, 0.5], [5.5, 0.5])
    path = np.array([[0.5, 0.5], [4.5, 0.5], [4.5, 4.5]])
    assert path_valid(occ, 1.0, path)
    occ[2, 4] = True
    np.testing.assert_array_equal(path_segment_validity(occ, 1.0, path), [True, False])
    assert not path_valid(occ, 1.0, path)
