"""The evaluator's Bezier values are the C library's on every CPU, whatever numpy dispatches to.

Blender's cubic solve calls the C library's double ``exp``, ``log``, ``cos`` and ``acos``; numpy
runs kernels of its own for them on some CPUs (AVX-512), which differ in the last bit now and
then. The oracle here is a line-by-line Python transcription of Blender's Bezier segment
(``BKE_fcurve_correct_bezpart``, ``findzero``, ``solve_cubic``, ``sqrt3d``, ``berekeny`` of
``blenkernel/intern/fcurve.cc``: float steps in numpy float32 scalars, double steps in Python
floats, the transcendental functions from ``math``, the C library). It is checked three ways:
numpy as this CPU dispatches it; numpy whose exp, log, cos and acos are nudged up to 4 units in
the last place (numpy's documented bound for its kernels: what another CPU's may give); and a
subprocess with numpy's optional CPU features turned off (the baseline kernels).
"""

import math
import os

import numpy as np
import pytest

from addon.core import _cubic, _libm, fcurve_eval as fe
from tests import dispatch

F = np.float32
SMALL = F(-1.0e-10)
HI = F(1.000001)


def sqrt3d(d):
    if d == 0.0:
        return 0.0
    return -math.exp(math.log(-d) / 3.0) if d < 0.0 else math.exp(math.log(d) / 3.0)


def ok(r):
    return SMALL <= r <= HI


def solve_cubic(c0, c1, c2, c3):
    """Blender's ``solve_cubic``: the accepted roots, float32, in its order."""
    out = []
    if c3 != 0.0:
        a, b, c = c2 / c3, c1 / c3, c0 / c3
        a = a / 3
        p = b / 3 - a * a
        q = (2 * a * a * a - a * b + c) / 2
        d = q * q + p * p * p
        if d > 0.0:
            t = math.sqrt(d)
            return [r for r in [F(sqrt3d(-q + t) + sqrt3d(-q - t) - a)] if ok(r)]
        if d == 0.0:
            t = sqrt3d(-q)
            return [r for r in (F(2 * t - a), F(-t - a)) if ok(r)]
        x = -q / math.sqrt(-(p * p * p))
        if not -1.0 <= x <= 1.0:                   # acos's domain error: NaN, never accepted
            return []
        phi = math.acos(x)
        t = math.sqrt(-p)
        p = math.cos(phi / 3)
        q = math.sqrt(3 - 3 * p * p)
        return [r for r in (F(2 * t * p - a), F(-t * (p + q) - a), F(-t * (p - q) - a)) if ok(r)]
    a, b, c = c2, c1, c0
    if a != 0.0:
        p = b * b - 4 * a * c
        if p > 0:
            p = math.sqrt(p)
            return [r for r in (F((-b - p) / (2 * a)), F((-b + p) / (2 * a))) if ok(r)]
        if p == 0:
            return [r for r in [F(-b / (2 * a))] if ok(r)]
        return out
    if b != 0.0:
        return [r for r in [F(-c / b)] if ok(r)]
    return [F(0.0)] if c == 0.0 else out


def segment_value(t, v1, v2, v3, v4):
    """``fcurve_eval_keyframes_interpolate`` inside one Bezier segment (float32 points (x, y))."""
    (x1, y1), (x2, y2), (x3, y3), (x4, y4) = v1, v2, v3, v4
    if abs(y1 - y4) < np.finfo(F).eps and abs(y2 - y3) < np.finfo(F).eps and abs(y3 - y4) < np.finfo(F).eps:
        return y1
    h1x, h1y, h2x, h2y = x1 - x2, y1 - y2, x4 - x3, y4 - y3      # BKE_fcurve_correct_bezpart
    span, len1, len2 = x4 - x1, abs(h1x), abs(h2x)
    if len1 + len2 != F(0):
        if len1 > span:
            fac = span / len1
            x2, y2 = x1 - fac * h1x, y1 - fac * h1y
        if len2 > span:
            fac = span / len2
            x3, y3 = x4 - fac * h2x, y4 - fac * h2y
    roots = solve_cubic(float(x1 - t), float(F(3) * (x2 - x1)), float(F(3) * (x1 - F(2) * x2 + x3)),
                        float(x4 - x1 + F(3) * (x2 - x3)))               # findzero
    if not roots:
        return F(0.0)
    u = roots[0]                                   # berekeny
    c0, c1, c2, c3 = y1, F(3) * (y2 - y1), F(3) * (y1 - F(2) * y2 + y3), y4 - y1 + F(3) * (y2 - y3)
    return c0 + u * c1 + u * u * c2 + u * u * u * c3


def blender_values(k, times):
    """The transcription at times strictly inside the keys, none within the key search's threshold."""
    out = []
    for t in times.astype(F):
        i = int(np.searchsorted(k.x, t)) - 1
        out.append(segment_value(t, (k.x[i], k.y[i]), (k.rx[i], k.ry[i]), (k.lx[i + 1], k.ly[i + 1]),
                                 (k.x[i + 1], k.y[i + 1])))
    return np.array(out, dtype=F)


def segment_points(k, times):
    """Each time's segment after the handle correction, float32: (x1, x2, x3, x4) and its index."""
    i = np.searchsorted(k.x, times.astype(F)) - 1
    x1, x2, x3, x4 = k.x[i], k.rx[i], k.lx[i + 1], k.x[i + 1]
    h1, h2, span = x1 - x2, x4 - x3, x4 - x1
    l1, l2 = np.abs(h1), np.abs(h2)
    some = l1 + l2 != 0
    with np.errstate(all="ignore"):
        x2 = np.where(some & (l1 > span), x1 - span / l1 * h1, x2)
        x3 = np.where(some & (l2 > span), x4 - span / l2 * h2, x3)
    return x1, x2, x3, x4


def rounding_margin(k, times):
    """How near each time's Bezier parameter, solved in double (Cardano, numpy's functions), lies to a
    float32 rounding boundary, over the size of what cancels in it: small where the last bit of an
    exp or log could move its float32. Only to choose the times worth checking; inf off that branch."""
    x1, x2, x3, x4 = segment_points(k, times)
    c0 = (x1 - times.astype(F)).astype(np.float64)
    c1, c2 = (F(3) * (x2 - x1)).astype(np.float64), (F(3) * (x1 - F(2) * x2 + x3)).astype(np.float64)
    c3 = (x4 - x1 + F(3) * (x2 - x3)).astype(np.float64)
    with np.errstate(all="ignore"):
        a, b, c = c2 / c3 / 3, c1 / c3, c0 / c3
        p, q = b / 3 - a * a, (2 * a * a * a - a * b + c) / 2
        d = q * q + p * p * p
        s = np.sqrt(d)
        ca, cb = np.cbrt(-q + s), np.cbrt(-q - s)
        r = ca + cb - a
        r32 = r.astype(F).astype(np.float64)
        half = np.abs(np.spacing(r.astype(F))).astype(np.float64) / 2
        boundary = np.where(r > r32, r32 + half, r32 - half)
        grow = [np.abs(v) * (np.abs(np.log(np.abs(v))) / 3 + 1) for v in (ca, cb)]     # log's error, cubed
        margin = np.abs(r - boundary) / ((grow[0] + grow[1] + np.abs(a)) * 2.0 ** -52)
    return np.where((c3 != 0) & (d > 0) & np.isfinite(margin), margin, np.inf)


def curves(seed):
    """Bake-like keys (one a frame or uneven, handles a third along the slope: near-degenerate
    cubics, far from frame 0 too) and random ones (long, short and overlapping handles), each with
    times inside the keys: the 600 whose parameter lies nearest a float32 rounding boundary for
    the size of what cancels in it (just after a key of a long segment, most), and 150 at random."""
    rng = np.random.default_rng(seed)
    out = []
    for first in (1.0, 240.0, 9601.0, 100003.0):
        for step in (1.0, 0.37, 2.9):
            x = first + np.cumsum(np.full(60, step) * rng.uniform(0.8, 1.2, 60))
            y = np.cos(9 * np.linspace(0, 1, 60) + rng.normal(0, 0.01, 60)) * 0.7
            slope, gap = np.gradient(y, x), np.diff(x)
            hl, hr = np.r_[step, gap] / 3, np.r_[gap, step] / 3              # a third of each segment
            out.append(fe.CurveKeys(x, y, x - hl, y - slope * hl, x + hr, y + slope * hr, ["BEZIER"] * 60))
    for _ in range(20):
        n = 12
        x = np.round(rng.uniform(-50, 50)) + np.cumsum(rng.uniform(0.05, 6, n))
        y = rng.normal(0, 1, n) * rng.choice([1e-7, 1.0, 300.0])
        reach = np.diff(x).mean() * rng.choice([0.3, 1.0, 3.0], size=(2, n)) * rng.random((2, n))
        slope = rng.normal(0, 3, (2, n))
        out.append(fe.CurveKeys(x, y, x - reach[0], y - slope[0] * reach[0], x + reach[1], y + slope[1] * reach[1],
                                ["BEZIER"] * n))
    for k in out:
        x = k.x.astype(np.float64)
        after = (k.x + F(1.2e-4))[:, None] + np.arange(800)[None, :] * np.spacing(k.x)[:, None]   # float32 steps
        t = np.concatenate([rng.uniform(x[0], x[-1], 20000), after.ravel(), (x - rng.uniform(1.2e-4, 0.05, (500, 1))).ravel()])
        t = np.unique(t[(t > x[0]) & (t < x[-1])].astype(F)).astype(np.float64)
        i = np.searchsorted(x, t)
        t = t[(np.abs(t - x[i]) > 1.2e-4) & (np.abs(t - x[i - 1]) > 1.2e-4)]    # none at a key
        near = t[np.argsort(rounding_margin(k, t))[:600]]
        yield k, np.sort(np.concatenate([near, rng.choice(t, 150, replace=False)]))


def assert_blenders(what):
    for c, (k, times) in enumerate(curves(11)):
        got = fe.evaluate(k, times).astype(F)
        ref = blender_values(k, times)
        same = (got.view(np.int32) == ref.view(np.int32)) | (np.isnan(got) & np.isnan(ref))
        if not same.all():
            i = np.flatnonzero(~same)[:3]
            pytest.fail(f"{what}, curve {c}: {int((~same).sum())} of {same.size} values differ from the C "
                        f"library's at times {times[i].tolist()}: {got[i].tolist()} against {ref[i].tolist()}")


def test_values_are_the_c_librarys_as_this_cpu_dispatches():
    assert_blenders("numpy as dispatched here")


def _nudged(f, rng):
    """``f`` with every result moved 4 units in the last place, up or down at random."""
    def g(a):
        out = np.array(f(a), dtype=np.float64)
        steps = rng.choice([-4, 4], out.shape)
        for _ in range(4):
            out = np.where(steps > 0, np.nextafter(out, np.inf), np.where(steps < 0, np.nextafter(out, -np.inf), out))
            steps = steps - np.sign(steps)
        return out
    return g


def test_values_are_the_c_librarys_whatever_kernels_numpy_has(monkeypatch):
    rng = np.random.default_rng(5)
    lib = _libm.Library(*(_nudged(f, rng) for f in (np.exp, np.log, np.cos, np.arccos)), vectorized=True)
    monkeypatch.setattr(_cubic, "NUMPY", lib)
    assert_blenders("numpy's transcendental functions up to 4 ulps off")


@pytest.mark.skipif(os.environ.get(dispatch.MARK) == "1", reason="already the baseline run")
def test_values_are_the_c_librarys_with_numpys_baseline_kernels():
    run = dispatch.baseline_run(os.path.abspath(__file__), "-k", "as_this_cpu_dispatches")
    dispatch.assert_baseline_passes(run, 1)
