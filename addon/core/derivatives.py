"""Analytic time derivatives of the SLERP and SQUAD curves: ``dq/dt`` and angular velocity.

Like scipy's ``RotationSpline`` gives rates, these give the exact velocity of the
curves :func:`addon.core.sample` evaluates, at any times, vectorized, with the same
signs as its samples (so ``q + dt·dq/dt`` is the next sample to first order).

SLERP, segment ``i`` with ``u = (t − t_i)/h_i``: ``q = cos(uθ) q_i + sin(uθ) p_i``, so
``dq/dt = θ/h_i · (−sin(uθ) q_i + cos(uθ) p_i)``, constant speed ``2θ/h_i`` rad/frame.

SQUAD, ``q = f₁ A + f₂ B`` with the key track ``A(u)``, the control track ``B(u)``,
``c = A·B = cos θ``, ``k = 2u(1 − u)`` and ``f₁ = sin((1 − k)θ)/sin θ``,
``f₂ = sin(kθ)/sin θ`` (the outer SLERP, not shortened)::

    dq/du = f₁' A + f₁ A' + f₂' B + f₂ B'
    f₂'   = k' θ cos(kθ)/sin θ − F(k, θ) c'        c' = A'·B + A·B'
    f₁'   = −k' θ cos((1 − k)θ)/sin θ − F(1 − k, θ) c'
    F(k, θ) = (k cos(kθ) sin θ − sin(kθ) cos θ) / sin³θ      (∂f/∂θ · dθ/dc)

``F`` tends to ``k(1 − k²)/3`` as ``θ → 0`` (where ``A`` meets ``B``, as at the end
keys, whose controls are the keys); below ``θ = 10⁻³`` its series
``k(1 − k²)/3 + θ² k(1 − k²)(4 − k²)/30`` is used (and ``sin kθ / sin θ``,
``θ cos kθ / sin θ`` by theirs), exact to about 1e-13.

At a key time the curve has two one-sided derivatives (they differ for SLERP):
``side='right'`` gives the one of the segment starting there (as ``sample`` assigns
key times), ``side='left'`` the one of the segment ending there. At the first and
the last key the inward derivative is given either way; outside the key range the
curve holds, and the derivative is 0.
"""

import numpy as np

from ._checks import as_times
from .algebra import hamilton
from .sampling import evaluate, prepare_segments, segment_tracks

__all__ = ["derivative", "sample_with_derivative", "evaluate_with_derivative", "angular_velocity", "SIDES",
           "check_side", "rate_of_turn"]

SIDES = ("right", "left")
_SERIES_BELOW = 1e-3


def _segments(kt, t, side):
    """Segment index per time and a mask of times strictly outside the key range."""
    n_seg = len(kt) - 1
    how = "right" if side == "right" else "left"
    seg = np.clip(np.searchsorted(kt, t, side=how) - 1, 0, n_seg - 1)
    outside = (t < kt[0]) | (t > kt[-1])
    return seg, outside


def _track(base, perp, theta, seg, u):
    """Point and u-derivative of the tracks ``cos(uθ) base + sin(uθ) perp``, component-major.

    ``base``, ``perp`` (4, S) per segment, ``theta`` (S,); ``seg``, ``u`` (n,). Returns two (4, n).
    """
    th = theta[seg]
    phi = u * th
    c, s = np.cos(phi), np.sin(phi)
    b, p = np.take(base, seg, axis=1), np.take(perp, seg, axis=1)
    return c * b + s * p, th * (c * p - s * b)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]


def _outer_weights(x, theta, sin_t, cos_t):
    """For the outer SLERP weight at fraction ``x``: ``sin(xθ)/sin θ``, ``θ cos(xθ)/sin θ`` and
    ``F(x, θ) = (x cos xθ sin θ − sin xθ cos θ)/sin³θ`` (its series below θ = 1e-3)."""
    cx, sx = np.cos(x * theta), np.sin(x * theta)
    small = theta < _SERIES_BELOW
    st = np.where(small, 1.0, sin_t)
    ratio, slope = sx / st, theta * cx / st
    F = (x * cx * sin_t - sx * cos_t) / st ** 3
    if small.any():                       # A meets B: near the end keys
        xs, ts = x[small], theta[small] ** 2
        x2 = xs * xs
        ratio[small] = xs * (1.0 + (1.0 - x2) * ts / 6.0)
        slope[small] = 1.0 + (1.0 - 3.0 * x2) * ts / 6.0
        F[small] = xs * (1 - x2) / 3.0 + ts * xs * (1 - x2) * (4 - x2) / 30.0
    return ratio, slope, F


def _squad_du(q, kt, t, seg, tracks):
    """SQUAD and its u-derivative at ``t`` (segments ``seg``), component-major (4, n)."""
    p1, th1, a, b, p2, th2 = tracks
    u = (t - kt[seg]) / np.diff(kt)[seg]
    A, dA = _track(q[:-1].T, p1.T, th1, seg, u)
    B, dB = _track(a.T, p2.T, th2, seg, u)
    c = _dot(A, B)
    d = B - c * A
    s = np.sqrt(_dot(d, d))
    theta = np.arctan2(s, c)
    dc = _dot(dA, B) + _dot(A, dB)
    k, dk = 2.0 * u * (1.0 - u), 2.0 - 4.0 * u
    f1, g1, F1 = _outer_weights(1.0 - k, theta, s, c)
    f2, g2, F2 = _outer_weights(k, theta, s, c)
    df1 = -dk * g1 - F1 * dc
    df2 = dk * g2 - F2 * dc
    return f1 * A + f2 * B, df1 * A + f1 * dA + df2 * B + f2 * dB


def sample_with_derivative(keys, key_times, times, method="SQUAD", clamp=False, side="right", turns=None):
    """The curve and its time derivative at ``times`` in one pass: ``(q, dq/dt)``.

    ``q`` equals :func:`addon.core.sample`'s to rounding (the same tracks, summed as
    ``f₁ A + f₂ B``); see :func:`derivative` for the arguments.

    Returns
    -------
    q : ndarray, shape times.shape + (4,)
    dq_dt : ndarray, shape times.shape + (4,), per frame
    """
    check_side(side)
    q, kt, L, long = prepare_segments(keys, key_times, method, turns)
    tracks = segment_tracks(q, kt, L, long, method, clamp) if len(q) > 1 else None
    return evaluate_with_derivative(q, kt, tracks, method, times, side)


def check_side(side):
    """``side`` if it is one of :data:`SIDES`, else ``ValueError``."""
    if side not in SIDES:
        raise ValueError(f"side must be one of {', '.join(SIDES)}, got {side!r}")
    return side


def evaluate_with_derivative(q, kt, tracks, method, times, side="right", name="times"):
    """The curve of prepared keys and its time derivative at ``times``, given its segment
    ``tracks`` (as :func:`addon.core.sampling.evaluate`): what :func:`sample_with_derivative`
    returns, the one home of the derivative formulas."""
    t_in = as_times(times, name)
    shape = t_in.shape
    t = t_in.ravel()
    if len(q) == 1 or len(t) == 0:
        return (np.broadcast_to(q[0], (len(t), 4)).reshape(shape + (4,)).copy(),
                np.zeros(shape + (4,)))
    seg, outside = _segments(kt, t, side)
    h = np.diff(kt)
    tc = np.clip(t, kt[0], kt[-1])
    if method == "SLERP":
        p, theta = tracks
        u = (tc - kt[seg]) / h[seg]
        val, du = _track(np.ascontiguousarray(q[:-1].T), np.ascontiguousarray(p.T), theta, seg, u)
    else:
        val, du = _squad_du(q, kt, tc, seg, tracks)
    du /= h[seg]
    du[:, outside] = 0.0
    return val.T.reshape(shape + (4,)), du.T.reshape(shape + (4,))


def derivative(keys, key_times, times, method="SQUAD", clamp=False, side="right", turns=None):
    """Time derivative ``dq/dt`` (per frame) of the curve ``sample`` evaluates.

    Parameters
    ----------
    keys, key_times, method, clamp, turns : as for :func:`addon.core.sample`
    times : array_like, shape (n,) or any shape, in frames
    side : {'right', 'left'}
        Which one-sided derivative to give at interior key times (see the module
        docstring); elsewhere both are the same.

    Returns
    -------
    ndarray, shape times.shape + (4,)
        Tangent to the unit sphere at ``sample(...)``'s point (``q · dq/dt = 0``).
    """
    return sample_with_derivative(keys, key_times, times, method, clamp, side, turns)[1]


def angular_velocity(keys, key_times, times, method="SQUAD", clamp=False, side="right", body=False,
                     turns=None):
    """Angular velocity (rad per frame) of the curve ``sample`` evaluates.

    ``ω = 2 (dq/dt) q*`` (vector part) in world axes, as the axis times the speed
    of the turn; ``body=True`` gives ``2 q* (dq/dt)``, the same in the rotating
    (camera's own) axes.

    Parameters
    ----------
    keys, key_times, times, method, clamp, side, turns : as for :func:`derivative`
    body : bool

    Returns
    -------
    ndarray, shape times.shape + (3,)
    """
    check_side(side)
    q, kt, L, long = prepare_segments(keys, key_times, method, turns)
    tracks = segment_tracks(q, kt, L, long, method, clamp) if len(q) > 1 else None
    return rate_of_turn(evaluate(q, kt, tracks, method, times),
                        evaluate_with_derivative(q, kt, tracks, method, times, side)[1], body)


def rate_of_turn(q, dq, body=False):
    """Angular velocity from the unit quaternions ``q`` and their rates ``dq`` (..., 4): ``2 (dq) q*``
    (world axes) or ``2 q* (dq)`` (``body``), the vector part, shape (..., 3)."""
    conj = q * np.array([1.0, -1.0, -1.0, -1.0])
    prod = hamilton(conj, dq) if body else hamilton(dq, conj)
    return 2.0 * prod[..., 1:]
