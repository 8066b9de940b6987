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
``k(1 − k²)/3 + θ² k(1 − k²)(4 − k²)/30`` is used, exact to about 1e-13.

At a key time the curve has two one-sided derivatives (they differ for SLERP):
``side='right'`` gives the one of the segment starting there (as ``sample`` assigns
key times), ``side='left'`` the one of the segment ending there. At the first and
the last key the inward derivative is given either way; outside the key range the
curve holds, and the derivative is 0.
"""

import numpy as np

from ._tracks import great_circle
from ._checks import as_times
from .algebra import hamilton
from .sampling import prepare_keys

__all__ = ["derivative", "angular_velocity", "SIDES"]

SIDES = ("right", "left")
_SERIES_BELOW = 1e-3


def _segments(kt, t, side):
    """Segment index per time and a mask of times strictly outside the key range."""
    n_seg = len(kt) - 1
    how = "right" if side == "right" else "left"
    seg = np.clip(np.searchsorted(kt, t, side=how) - 1, 0, n_seg - 1)
    outside = (t < kt[0]) | (t > kt[-1])
    return seg, outside


def _track(base, perp, theta, u):
    """Point and u-derivative of the tracks ``cos(uθ) base + sin(uθ) perp`` (n, 4)."""
    phi = (u * theta)[:, None]
    c, s = np.cos(phi), np.sin(phi)
    return c * base + s * perp, theta[:, None] * (c * perp - s * base)


def _F(k, theta, sin_t):
    """(k cos kθ sin θ − sin kθ cos θ) / sin³θ, with its series for small θ."""
    small = theta < _SERIES_BELOW
    st = np.where(small, 1.0, sin_t)
    direct = (k * np.cos(k * theta) * sin_t - np.sin(k * theta) * np.cos(theta)) / st ** 3
    k2 = k * k
    series = k * (1 - k2) / 3.0 + theta ** 2 * k * (1 - k2) * (4 - k2) / 30.0
    return np.where(small, series, direct)


def _ratio(x, theta, sin_t):
    """sin(xθ)/sin θ and θ cos(xθ)/sin θ, finite at θ = 0 (where they are x and 1)."""
    tiny = sin_t < 1e-300
    st = np.where(tiny, 1.0, sin_t)
    r = np.where(tiny, x, np.sin(x * theta) / st)
    d = np.where(tiny, 1.0, theta * np.cos(x * theta) / st)
    return r, d


def _squad_du(q, kt, t, seg, clamp):
    from .squad import squad_controls

    a, b = squad_controls(q, kt, clamp)
    p1, th1 = great_circle(q[:-1], q[1:])
    p2, th2 = great_circle(a, b)
    u = (t - kt[seg]) / np.diff(kt)[seg]
    A, dA = _track(q[:-1][seg], p1[seg], th1[seg], u)
    B, dB = _track(a[seg], p2[seg], th2[seg], u)
    c = np.einsum("ij,ij->i", A, B)
    d = B - c[:, None] * A
    s = np.sqrt(np.einsum("ij,ij->i", d, d))
    theta = np.arctan2(s, c)
    sin_t = np.sin(theta)
    dc = np.einsum("ij,ij->i", dA, B) + np.einsum("ij,ij->i", A, dB)
    k, dk = 2.0 * u * (1.0 - u), 2.0 - 4.0 * u
    f1, g1 = _ratio(1.0 - k, theta, sin_t)
    f2, g2 = _ratio(k, theta, sin_t)
    df1 = -dk * g1 - _F(1.0 - k, theta, sin_t) * dc
    df2 = dk * g2 - _F(k, theta, sin_t) * dc
    return (df1[:, None] * A + f1[:, None] * dA + df2[:, None] * B + f2[:, None] * dB)


def derivative(keys, key_times, times, method="SQUAD", clamp=False, side="right"):
    """Time derivative ``dq/dt`` (per frame) of the curve ``sample`` evaluates.

    Parameters
    ----------
    keys, key_times, method, clamp : as for :func:`addon.core.sample`
    times : array_like, shape (n,) or any shape, in frames
    side : {'right', 'left'}
        Which one-sided derivative to give at interior key times (see the module
        docstring); elsewhere both are the same.

    Returns
    -------
    ndarray, shape times.shape + (4,)
        Tangent to the unit sphere at ``sample(...)``'s point (``q · dq/dt = 0``).
    """
    if side not in SIDES:
        raise ValueError(f"side must be one of {', '.join(SIDES)}, got {side!r}")
    q, kt = prepare_keys(keys, key_times, method)
    t_in = as_times(times)
    shape = t_in.shape
    t = t_in.ravel()
    out = np.zeros((len(t), 4))
    if len(q) == 1 or len(t) == 0:
        return out.reshape(shape + (4,))
    seg, outside = _segments(kt, t, side)
    h = np.diff(kt)
    if method == "SLERP":
        p, theta = great_circle(q[:-1], q[1:])
        u = (t - kt[seg]) / h[seg]
        _, du = _track(q[:-1][seg], p[seg], theta[seg], u)
    else:
        du = _squad_du(q, kt, t, seg, clamp)
    out = du / h[seg][:, None]
    out[outside] = 0.0
    return out.reshape(shape + (4,))


def angular_velocity(keys, key_times, times, method="SQUAD", clamp=False, side="right", body=False):
    """Angular velocity (rad per frame) of the curve ``sample`` evaluates.

    ``ω = 2 (dq/dt) q*`` (vector part) in world axes, as the axis times the speed
    of the turn; ``body=True`` gives ``2 q* (dq/dt)``, the same in the rotating
    (camera's own) axes.

    Parameters
    ----------
    keys, key_times, times, method, clamp, side : as for :func:`derivative`
    body : bool

    Returns
    -------
    ndarray, shape times.shape + (3,)
    """
    from .sampling import sample

    dq = derivative(keys, key_times, times, method, clamp, side)
    q = sample(keys, key_times, times, method, clamp)
    conj = q * np.array([1.0, -1.0, -1.0, -1.0])
    prod = hamilton(conj, dq) if body else hamilton(dq, conj)
    return 2.0 * prod[..., 1:]
