"""``addon.core.fcurve_eval`` without Blender: each rule against an oracle of the test's own.

Bit-for-bit agreement with ``fcurve.evaluate`` is tests/blender/test_fcurve_eval.py;
here the curves are checked against what they must be mathematically (the cubic
Hermite that thirds handles give, straight lines, held values, a float64 Bezier), the
key search against a line-by-line Python transcription of Blender's, and bad input
against one clear ValueError line.
"""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from addon.core import fcurve_eval as fe

F32_MAX = float(np.finfo(np.float32).max)


def keys(x, y, lx, ly, rx, ry, ipo="BEZIER", ext="CONSTANT"):
    n = len(x)
    return fe.CurveKeys(x, y, lx, ly, rx, ry, [ipo] * n if isinstance(ipo, str) else ipo, ext)


def hermite(x, y, s_in, s_out, t):
    """Cubic Hermite through (x, y), slopes ``s_out`` leaving and ``s_in`` reaching each key, float64."""
    i = np.clip(np.searchsorted(x, t, side="right") - 1, 0, len(x) - 2)
    h = x[i + 1] - x[i]
    u = (t - x[i]) / h
    h00, h10, h01, h11 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2, u**3 - u**2
    return h00 * y[i] + h10 * h * s_out[i] + h01 * y[i + 1] + h11 * h * s_in[i + 1]


def bezier64(p, t):
    """A Bezier segment's value at frames ``t`` in float64: x(u) = t by bisection, then y(u)."""
    (x0, y0), (x1, y1), (x2, y2), (x3, y3) = p

    def b(a0, a1, a2, a3, u):
        return (1 - u) ** 3 * a0 + 3 * u * (1 - u) ** 2 * a1 + 3 * u * u * (1 - u) * a2 + u**3 * a3

    lo, hi = np.zeros_like(t), np.ones_like(t)
    for _ in range(60):
        mid = (lo + hi) / 2
        below = b(x0, x1, x2, x3, mid) < t
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return b(y0, y1, y2, y3, (lo + hi) / 2)


def test_thirds_handles_give_the_cubic_hermite(rng):
    # Keys 3 frames apart, handles 1 frame out: the frame cubic is exactly linear in float.
    x = np.arange(0.0, 60.0, 3.0)
    y, s = rng.normal(0, 1, len(x)), rng.normal(0, 1, len(x))
    k = keys(x, y, x - 1, y - s, x + 1, y + s)
    y32, ly, ry = (a.astype(np.float64) for a in (k.y, k.ly, k.ry))     # the slopes as stored
    t = rng.uniform(x[0], x[-1], 5000).astype(np.float32).astype(np.float64)   # as evaluate rounds it
    assert np.abs(fe.evaluate(k, t) - hermite(x, y32, y32 - ly, ry - y32, t)).max() < 1e-5


def test_uneven_thirds_handles_follow_the_hermite(rng):
    # Uneven gaps: thirds are not exact in float32 (near-degenerate cubics, as a bake's).
    x = np.cumsum(rng.uniform(0.5, 4.0, 40))
    h = np.diff(x)
    hl, hr = np.r_[h[:1], h] / 3, np.r_[h, h[-1:]] / 3
    y, s = rng.normal(0, 1, len(x)), rng.normal(0, 1, len(x))
    k = keys(x, y, x - hl, y - s * hl, x + hr, y + s * hr)
    t = rng.uniform(x[0], x[-1], 5000).astype(np.float32).astype(np.float64)
    assert np.abs(fe.evaluate(k, t) - hermite(x, y, s, s, t)).max() < 1e-4


def test_general_bezier_against_float64(rng):
    for _ in range(50):
        x = np.sort(rng.uniform(0, 10, 2)) + [0, 0.5]
        span = x[1] - x[0]
        rx, lx = x[0] + span * rng.uniform(0.1, 0.9), x[1] - span * rng.uniform(0.1, 0.9)
        y, ry, ly = rng.normal(0, 1, 2), rng.normal(0, 1), rng.normal(0, 1)
        k = keys(x, y, [x[0] - 1, lx], [0, ly], [rx, x[1] + 1], [ry, 0])
        x32, ys = k.x.astype(float), [float(v) for v in (k.y[0], k.ry[0], k.ly[1], k.y[1])]
        t = np.linspace(x32[0], x32[1], 203)[1:-1]
        p = list(zip((x32[0], float(k.rx[0]), float(k.lx[1]), x32[1]), ys))
        assert np.abs(fe.evaluate(k, t) - bezier64(p, t)).max() < 1e-4


def test_long_handles_are_shortened_to_the_segment():
    # A right handle 4 segments long acts as the same handle scaled to one segment.
    k = keys([0, 2], [0, 1], [-1, 1.5], [0, 1.2], [8, 3], [4, 1])
    t = np.linspace(0.01, 1.99, 99)
    p = [(0, 0), (2, 1), (1.5, 1.2), (2, 1)]
    assert np.abs(fe.evaluate(k, t) - bezier64(p, t)).max() < 1e-5


def test_linear_and_constant_segments(rng):
    x = np.cumsum(rng.uniform(0.5, 3, 30))
    y = rng.normal(0, 5, 30)
    ipo = rng.choice(["CONSTANT", "LINEAR"], 30)
    k = keys(x, y, x - 1, y, x + 1, y, ipo)
    t = rng.uniform(x[0], x[-1], 4000).astype(np.float32)
    i = np.clip(np.searchsorted(k.x, t, side="right") - 1, 0, len(x) - 2)
    near = (np.abs(t - k.x[i]) <= np.float32(1e-4)) | (np.abs(t - k.x[i + 1]) <= np.float32(1e-4))
    t, i = t[~near].astype(np.float64), i[~near]                              # not a key's value
    xs, ys = k.x.astype(np.float64), k.y.astype(np.float64)
    line = ys[i] + (t - xs[i]) / (xs[i + 1] - xs[i]) * (ys[i + 1] - ys[i])
    got = fe.evaluate(k, t)
    const = k.interpolation[i] == 0
    assert np.array_equal(got[const], ys[i][const])
    assert np.abs(got[~const] - line[~const]).max() < 1e-5 * np.abs(y).max()


def test_times_within_the_threshold_give_the_key_value():
    k = keys([0, 1, 2], [0, 10, 0], [0, 1, 2], [0, 10, 0], [0, 1, 2], [0, 10, 0], "LINEAR")
    assert np.all(fe.evaluate(k, [1 - 0.9e-4, 1 + 0.9e-4, 1.0]) == 10)
    near = fe.evaluate(k, [1 - 1.1e-4, 1 + 1.1e-4])
    assert np.all(near < 10) and np.allclose(near, 10 - 1.1e-3, atol=1e-5)


def test_flat_segments_hold_the_first_value():
    # All four values within FLT_EPSILON: y1 exactly, with none of the cubic's noise.
    k = keys([0, 2], [1e-8, 0], [-1, 1], [0, 5e-8], [1, 3], [-3e-8, 0])
    assert np.all(fe.evaluate(k, np.linspace(0.1, 1.9, 19)) == np.float32(1e-8))


def test_extrapolation():
    x, y = [0.0, 1, 2], [1.0, 3, 2]
    lx, ly, rx, ry = [-1.0, 0.5, 1.5], [0.5, 3, 2], [1.0, 1.5, 4], [1.5, 3, 1]
    before, after = [-2.0, -0.5], [2.0, 3.0, 6.0]
    lin = keys(x, y, lx, ly, rx, ry, "LINEAR", "LINEAR")
    assert np.allclose(fe.evaluate(lin, before + after), [-3, 0, 2, 1, -2])   # slope to the neighbour
    bez = keys(x, y, lx, ly, rx, ry, "BEZIER", "LINEAR")
    assert np.allclose(fe.evaluate(bez, before + after), [0, 0.75, 2, 1.5, 0])  # the outer handle's slope
    for k in (keys(x, y, lx, ly, rx, ry, "BEZIER"),                       # CONSTANT extrapolation
              keys(x, y, lx, ly, rx, ry, ["CONSTANT", "BEZIER", "CONSTANT"], "LINEAR")):   # CONSTANT end keys
        assert np.array_equal(fe.evaluate(k, before + after), [1, 1, 2, 2, 2])
    one = keys([5.0], [2.0], [4.0], [1.0], [7.0], [6.0], "BEZIER", "LINEAR")
    assert np.allclose(fe.evaluate(one, [3, 5, 6]), [0, 2, 4])
    assert np.array_equal(fe.evaluate(keys([5.0], [2.0], [4.0], [1.0], [7.0], [6.0], "LINEAR", "LINEAR"), [3, 9]), [2, 2])


def test_no_keys_nan_and_infinite_times():
    assert np.array_equal(fe.evaluate(keys([], [], [], [], [], []), [0, 1]), [0, 0])
    k = keys([0.0, 1], [1.0, 1.25], [-1, 0.5], [1, 5], [0.5, 2], [1, 5], "LINEAR", "LINEAR")
    v = fe.evaluate(k, [np.nan, np.inf, 1e39, F32_MAX, -np.inf, -F32_MAX])
    assert v[0] == 1                                       # Blender's search ends on key 0
    assert v[1] == v[2] == v[3] and v[4] == v[5]           # clamped to ±FLT_MAX, as its RNA does
    assert np.allclose(v[[1, 4]], [0.25 * F32_MAX, -0.25 * F32_MAX], rtol=1e-6)


def test_shared_solve_equals_each_channel(rng):
    x = np.cumsum(rng.uniform(0.2, 3, 60))
    lx, rx = x - rng.uniform(0, 2, 60), x + rng.uniform(0, 2, 60)
    ys, lys, rys = (rng.normal(0, 1, (60, 3)) for _ in range(3))
    ipo = rng.choice([0, 1, 2], 60)
    t = np.concatenate([rng.uniform(x[0] - 3, x[-1] + 3, 3000), x, x + 5e-5])
    got = fe.evaluate_shared(x, lx, rx, ys, lys, rys, ipo, "LINEAR", t)
    assert got.shape == (len(t), 3) and got.dtype == np.float64
    for c in range(3):
        one = fe.evaluate(keys(x, ys[:, c], lx, lys[:, c], rx, rys[:, c], ipo, "LINEAR"), t)
        assert np.array_equal(got[:, c], one)


@pytest.mark.parametrize("first, channels", [(1.0, 4), (3000.0, 4), (200_000.0, 4), (1.0, 12)])
def test_sorted_times_equal_the_same_times_shuffled(rng, first, channels):
    # Sorted times take the path that solves repeated frame cubics once (a bake's keys on every
    # frame, handles at thirds, checks at eighths); shuffled times solve each one. Same bits.
    n = 3000
    x = first + np.arange(n, dtype=np.float64)
    ys = np.cumsum(rng.normal(0, 0.01, (n, channels)), axis=0)
    ys[:, 2] = 0.5                                           # flat
    slope = np.gradient(ys, axis=0)
    pairs = rng.choice(np.arange(0, n - 2, 3), 30, replace=False)       # neighbours at offsets of their own
    jitter = np.concatenate([pairs, pairs + 1]) + rng.uniform(0.01, 0.99, 60)
    t = np.sort(np.concatenate([first + np.arange(8 * (n - 1) + 1) / 8.0, x + 1e-4, x - 9e-5,
                                first + jitter, [first - 2, first + n + 2]]))
    args = (x, x - 1 / 3, x + 1 / 3, ys, ys - slope / 3, ys + slope / 3, np.full(n, 2), "LINEAR")
    got = fe.evaluate_shared(*args, t)
    order = rng.permutation(len(t))
    shuffled = np.empty_like(got)
    shuffled[order] = fe.evaluate_shared(*args, t[order])
    assert np.array_equal(got.view(np.int64), shuffled.view(np.int64))


def test_no_channels_give_no_values():
    x = np.arange(1.0, 400.0)
    none = np.zeros((len(x), 0))
    got = fe.evaluate_shared(x, x - 1 / 3, x + 1 / 3, none, none, none, np.full(len(x), 2), "CONSTANT",
                             np.arange(8.0, 8 * 399.0) / 8)
    assert got.shape == (8 * 399 - 8, 0)


def blender_search(x, frame, thresh=np.float32(0.0001)):
    """BKE_fcurve_bezt_binarysearch_index_ex, line by line (float32 comparisons)."""
    def eqt(a, b):
        return (a - b) <= thresh if a > b else (b - a) <= thresh
    n = len(x)
    if eqt(frame, x[0]):
        return 0, True
    if frame < x[0]:
        return 0, False
    if eqt(frame, x[n - 1]):
        return n - 1, True
    if frame > x[n - 1]:
        return n, False
    start, end, loops = 0, n, 0
    while start <= end and loops < 2 * n:
        mid = start + (end - start) // 2
        if eqt(frame, x[mid]):
            return mid, True
        if frame > x[mid]:
            start = mid + 1
        elif frame < x[mid]:
            end = mid - 1
        loops += 1
    return start, False


def test_key_search_is_blenders(rng):
    for _ in range(200):
        n = int(rng.integers(1, 40))
        x = np.cumsum(rng.choice([0.0, 3e-5, 1e-4, 2e-4, 0.01, 1.0], n)).astype(np.float32)
        t = np.concatenate([x, x + np.float32(1e-4), x - np.float32(1e-4), rng.uniform(x[0] - 1, x[-1] + 1, 30)])
        t = t.astype(np.float32)
        a, exact = fe._search(x, t)
        ref = [blender_search(x, tt) for tt in t]
        assert a.tolist() == [r[0] for r in ref] and exact.tolist() == [r[1] for r in ref]
        # and a time on a key the search visits has that key's value
        y = np.arange(n, dtype=np.float64)
        inside = (t > x[0]) & (t < x[-1])
        got = fe.evaluate(keys(x, y, x, y, x, y, "LINEAR"), t[inside & exact])
        assert np.array_equal(got, y[a[inside & exact]])


def test_fast_search_equals_blenders(rng):
    # Two keys 1e-4 apart past the last one force the line-by-line search everywhere;
    # the curve up to the old last key is the same, and so must be every value there.
    x = np.cumsum(rng.uniform(0.001, 2, 50))
    y, lx, rx = rng.normal(0, 1, 50), x - rng.uniform(0, 1, 50), x + rng.uniform(0, 1, 50)
    ly, ry = rng.normal(0, 1, 50), rng.normal(0, 1, 50)
    ipo = rng.choice([0, 1, 2], 50)
    far = [x[-1] + 10, x[-1] + 10 + 1e-4]
    k = keys(x, y, lx, ly, rx, ry, ipo)
    k2 = keys(np.r_[x, far], np.r_[y, 0, 0], np.r_[lx, far], np.r_[ly, 0, 0], np.r_[rx, far], np.r_[ry, 0, 0],
              np.r_[ipo, 2, 2])
    t = np.concatenate([x, x + 1e-4, x - 1e-4, x + 9e-5, rng.uniform(x[0] - 1, x[-1], 2000)])
    t = t[t.astype(np.float32) <= k.x[-1]]
    assert np.array_equal(fe.evaluate(k, t), fe.evaluate(k2, t))


@given(st.lists(st.tuples(st.floats(0.02, 5), st.floats(-10, 10), st.floats(0, 3), st.floats(-10, 10),
                          st.floats(0, 3), st.floats(-10, 10)), min_size=2, max_size=6),
       st.lists(st.floats(0, 1), min_size=1, max_size=20))
def test_bezier_values_stay_in_the_control_hull(spec, where):
    gap, y, left, ly, right, ry = (np.array(v) for v in zip(*spec))
    x = np.cumsum(gap)
    k = keys(x, y, x - left, ly, x + right, ry)
    pos = np.array(where) * (len(x) - 1)
    i = np.minimum(pos.astype(int), len(x) - 2)
    t = k.x[i] + (k.x[i + 1] - k.x[i]) * (pos - i)
    v = fe.evaluate(k, t)
    pts = np.stack([k.y[i], k.ry[i], k.ly[i + 1], k.y[i + 1]])
    tol = 1e-5 * (1 + np.abs(pts).max(axis=0))
    assert np.all((v >= pts.min(axis=0) - tol) & (v <= pts.max(axis=0) + tol))


def test_from_flat_reads_foreach_get_buffers():
    k = fe.CurveKeys.from_flat([0, 1, 2, 3], [-1, 1, 1, 3], [1, 1, 3, 3], [2, 1], "LINEAR")
    assert k.x.tolist() == [0, 2] and k.y.tolist() == [1, 3] and k.lx.tolist() == [-1, 1]
    assert k.ry.tolist() == [1, 3] and k.interpolation.tolist() == [2, 1] and k.extrapolation == "LINEAR"


GOOD = dict(x=[0, 1], y=[0, 1], lx=[-1, 0.5], ly=[0, 1], rx=[0.5, 2], ry=[0, 1], interpolation=[2, 2])


@pytest.mark.parametrize("change, words", [
    (dict(x=[1, 0]), "sorted"),
    (dict(x=[np.nan, 1]), "not NaN"),
    (dict(x=[[0, 1]]), "x must have shape (n,)"),
    (dict(ly=[0, 1, 2]), "ly must have shape (n,)"),
    (dict(y="ab"), "y must be numbers"),
    (dict(interpolation=["BEZIER", "SINE"]), "'SINE' is not modelled"),
    (dict(interpolation=[2, 3]), "interpolation[1] = 3 is not modelled"),
    (dict(interpolation=[2.0, 1.0]), "enum ints or names"),
    (dict(interpolation=[2]), "shape (2,)"),
    (dict(extrapolation="CYCLIC"), "extrapolation must be 'CONSTANT' or 'LINEAR'"),
])
def test_bad_keys_are_refused_in_one_line(change, words):
    with pytest.raises(ValueError) as err:
        fe.CurveKeys(**{**GOOD, "extrapolation": "CONSTANT", **change})
    assert words in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("call, words", [
    (lambda k: fe.evaluate(k, [[0, 1]]), "times must be 1-D"),
    (lambda k: fe.evaluate(k, ["a"]), "times must be numbers"),
    (lambda k: fe.evaluate(GOOD, [0]), "keys must be a CurveKeys"),
    (lambda k: fe.evaluate_shared([0, 1], [0, 1], [0, 1], [0, 1], [0, 1], [0, 1], [2, 2], "CONSTANT", [0]),
     "ys must have shape (n, C)"),
    (lambda k: fe.evaluate_shared([0, 1], [0, 1], [0, 1], np.zeros((2, 3)), np.zeros((2, 2)), np.zeros((2, 3)),
                                  [2, 2], "CONSTANT", [0]), "lys must have shape (n, C)"),
])
def test_bad_calls_are_refused_in_one_line(call, words):
    k = fe.CurveKeys(**GOOD)
    with pytest.raises(ValueError) as err:
        call(k)
    assert words in str(err.value) and "\n" not in str(err.value)
