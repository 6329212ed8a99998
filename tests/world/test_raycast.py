import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from smelldiff.world import ray_box_distance


def march(origin, direction, boxes, max_range, step=1e-3):
    """Brute force: march along the ray, then bisect the first inside sample to 1e-9 m."""
    t = np.arange(0.0, max_range + step, step)
    pts = origin + t[:, None] * direction
    inside = np.zeros(len(t), dtype=bool)
    for lo, hi in boxes:
        inside |= np.all((pts >= lo) & (pts <= hi), axis=1)
    hits = np.flatnonzero(inside)
    if len(hits) == 0:
        return np.inf
    k = hits[0]
    if k == 0:
        return 0.0
    a, b = t[k - 1], t[k]

    def is_inside(s):
        x = origin + s * direction
        return any(np.all((x >= lo) & (x <= hi)) for lo, hi in boxes)

    while b - a > 1e-10:
        m = 0.5 * (a + b)
        a, b = (a, m) if is_inside(m) else (m, b)
    return b if b <= max_range else np.inf


def chord(origin, direction, lo, hi, max_range):
    t0, t1 = 0.0, max_range
    for a in range(len(origin)):
        if direction[a] == 0:
            if not lo[a] <= origin[a] <= hi[a]:
                return 0.0
            continue
        with np.errstate(over="ignore"):  # a tiny component sends the far slab time to infinity
            ta, tb = sorted(((lo[a] - origin[a]) / direction[a], (hi[a] - origin[a]) / direction[a]))
        t0, t1 = max(t0, ta), min(t1, tb)
    return max(0.0, t1 - t0)


@st.composite
def rays(draw):
    d = draw(st.sampled_from([2, 3]))
    coord = st.floats(0.0, 6.0, allow_nan=False, allow_subnormal=False)
    boxes = []
    for _ in range(draw(st.integers(1, 4))):
        lo = np.array([draw(coord) for _ in range(d)])
        size = np.array([draw(st.floats(0.05, 2.0)) for _ in range(d)])
        boxes.append((lo, lo + size))
    origin = np.array([draw(coord) for _ in range(d)])
    direction = np.array([draw(st.one_of(st.just(0.0), st.floats(-1, 1, allow_subnormal=False))) for _ in range(d)])
    if np.linalg.norm(direction) < 1e-3:
        direction[0] = 1.0
    return origin, direction / np.linalg.norm(direction), boxes


@given(rays(), st.sampled_from([3.0, 8.0]))
# on a face with a direction component far below the float resolution of its coordinate (parallel) ...
@example(ray=(np.array([0.0, 1.0]), np.array([1.0, -8.56395647e-200]), [(np.array([1.0, 1.0]), np.array([2.0, 2.0]))]),
         max_range=3.0)
# ... and a tiny component that does move a zero coordinate into a face equally close to zero (not parallel)
@example(ray=(np.array([0.0, 1.0]), np.array([5.91613153e-128, -1.0]), [(np.array([5.91613153e-128, 0.0]),
                                                                          np.array([1.0, 1.0]))]), max_range=3.0)
# a corner grazed on the way to a farther box, which the march steps over
@example(ray=(np.array([0.0, 1.0]), np.array([0.70710678, 0.70710678]),
              [(np.array([1.0, 3.0]), np.array([3.0, 4.0])), (np.array([1.0, 0.0]), np.array([2.0, 2.0]))]),
         max_range=3.0)
@settings(max_examples=200, deadline=None)
def test_slab_distance_equals_brute_force_march(ray, max_range):
    origin, direction, boxes = ray
    arr = np.stack([np.stack(b) for b in boxes])
    got = ray_box_distance(origin[None], direction[None], arr, max_range)[0]
    want = march(origin, direction, boxes, max_range)
    if got == want or abs(got - want) < 1e-6:  # the same distance, or both misses
        return
    # otherwise the march stepped over a contact whose chord through its box is shorter than the
    # step (a corner or an edge grazed): the slab hit is nearer, and it is that grazing contact
    assert got < want
    assert any(chord(origin, direction, lo, hi, max_range) < 2e-3
               and abs(ray_box_distance(origin[None], direction[None], np.stack([lo, hi])[None], max_range)[0] - got)
               < 1e-6 for lo, hi in boxes)


def test_simple_cases():
    boxes = np.array([[[4.0, 2.4], [5.0, 3.6]]])
    d = ray_box_distance(np.array([[1.0, 3.0], [1.0, 3.0], [4.5, 3.0]]),
                         np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]]), boxes)
    np.testing.assert_allclose(d[[0, 2]], [3.0, 0.0])
    assert np.isinf(d[1])
    far = ray_box_distance(np.array([[-5.0, 3.0]]), np.array([[1.0, 0.0]]), boxes, max_range=8.0)
    assert np.isinf(far[0])  # hit at 9 m is beyond the 8 m limit
