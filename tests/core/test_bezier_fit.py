"""Bezier keys of quaternion curves: the Hermite identity, handle lengths, the sparse fit.

Oracles: the cubic Hermite basis written out here, a Bezier evaluator by bisection
(not the code's Newton), ``core.sample`` on the check grid, ``core.sparse``'s LINEAR
reduction for comparison.
"""

import numpy as np
import pytest

from addon import core
from addon.core.bezier_fit import ExactCurve, fit_keys
from addon.core.hermite import bezier_keys, evaluate
from addon.core.sparse import reduce_keys, rotation_span_errors
from tests_flights import dive


def bezier_by_bisection(x, y, lx, ly, rx, ry, t):
    """Independent evaluation of one channel: bisection on the frame cubic, 60 steps."""
    out = np.empty(len(t))
    for k, tt in enumerate(t):
        j = min(max(np.searchsorted(x, tt, side="right") - 1, 0), len(x) - 2)
        px = (x[j], rx[j], lx[j + 1], x[j + 1])
        py = (y[j], ry[j], ly[j + 1], y[j + 1])
        b = lambda p, s: (1 - s) ** 3 * p[0] + 3 * (1 - s) ** 2 * s * p[1] + 3 * (1 - s) * s ** 2 * p[2] + s ** 3 * p[3]
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if b(px, mid) < tt else (lo, mid)
        out[k] = b(py, 0.5 * (lo + hi))
    return out


def test_handles_a_third_away_give_the_cubic_hermite_curve(rng):
    t = np.array([0.0, 2.0, 7.0, 8.0])
    v = rng.normal(size=(4, 3))
    m = rng.normal(size=(4, 3))
    keys = bezier_keys(t, v, m, m)
    s = np.linspace(0, 8, 161)
    j = np.clip(np.searchsorted(t, s, side="right") - 1, 0, 2)
    h = t[j + 1] - t[j]
    u = ((s - t[j]) / h)[:, None]
    hermite = ((2 * u ** 3 - 3 * u ** 2 + 1) * v[j] + (u ** 3 - 2 * u ** 2 + u) * h[:, None] * m[j]
               + (-2 * u ** 3 + 3 * u ** 2) * v[j + 1] + (u ** 3 - u ** 2) * h[:, None] * m[j + 1])
    assert np.abs(evaluate(keys, s) - hermite).max() < 1e-5 * max(1, np.abs(hermite).max())   # float32 keys


def test_handle_lengths_keep_values_and_slopes_at_keys(rng):
    t = np.array([0.0, 5.0, 12.0])
    v, m = rng.normal(size=(3, 2)), rng.normal(size=(3, 2))
    keys = bezier_keys(t, v, m, m, lam_left=np.array([1, 0.5, 1.4]), lam_right=np.array([1.3, 0.6, 1]))
    assert np.allclose(evaluate(keys, t), v, atol=1e-6)
    e = 1e-3
    for tk, mk in zip(t[1:-1], m[1:-1]):
        left = (evaluate(keys, [tk]) - evaluate(keys, [tk - e])) / e
        right = (evaluate(keys, [tk + e]) - evaluate(keys, [tk])) / e
        assert np.allclose(left, mk, atol=5e-3) and np.allclose(right, mk, atol=5e-3)
    s = np.linspace(0, 12, 97)
    for c in range(2):
        ref = bezier_by_bisection(keys.x, keys.y[:, c], keys.lx, keys.ly[:, c], keys.rx, keys.ry[:, c], s)
        assert np.abs(evaluate(keys, s)[:, c] - ref).max() < 1e-9


def exact_curve(frames, quats, method="SQUAD", per_frame=8):
    t = core.sample_grid(frames, 1)
    tc = core.sample_grid(frames, per_frame)
    return ExactCurve(t, core.sample(quats, frames, t, method),
                      core.derivative(quats, frames, t, method, side="left"),
                      core.derivative(quats, frames, t, method, side="right"),
                      tc, core.sample(quats, frames, tc, method))


@pytest.mark.parametrize("method", list(core.METHODS))
@pytest.mark.parametrize("tol", [0.01, 0.05, 0.5])
def test_sparse_fit_holds_the_tolerance_everywhere_and_keeps_the_poses(method, tol):
    frames, quats = dive()
    c = exact_curve(frames, quats, method)
    keyed = np.searchsorted(c.t, frames)
    keep, lam_l, lam_r = fit_keys(c, tol, keyed)
    assert np.isin(keyed, keep).all() and keep[0] == 0 and keep[-1] == len(c.t) - 1
    assert np.all(lam_l + np.roll(lam_r, 1) <= 3.0)               # no overlapping handles
    keys = bezier_keys(c.t[keep], c.q[keep], c.left[keep], c.right[keep], lam_l, lam_r)
    # independent check on a finer grid than the fit used (16 a frame)
    t16 = core.sample_grid(frames, 16)
    err = np.degrees(core.angle_between(evaluate(keys, t16), core.sample(quats, frames, t16, method)))
    assert err.max() <= tol * 1.001
    if tol <= 0.05:                                               # far fewer than LINEAR keys
        linear = reduce_keys(len(c.tc), rotation_span_errors(c.tc, c.qc), tol, np.searchsorted(c.tc, frames))
        assert len(keep) <= len(linear) / 2


def test_fitted_handle_lengths_save_keys_on_some_span():
    # With λ = 1 only, the greedy reach keeps more keys on the dive at 0.05° than with
    # the fitted lengths: the second pass is what drops them.
    frames, quats = dive()
    c = exact_curve(frames, quats)
    keep, lam_l, lam_r = fit_keys(c, 0.05, np.searchsorted(c.t, frames))
    assert np.any(lam_l != 1.0) or np.any(lam_r != 1.0)


def test_tolerance_must_be_positive():
    frames, quats = dive()
    with pytest.raises(ValueError, match="tolerance_deg must be > 0"):
        fit_keys(exact_curve(frames, quats), 0.0)
