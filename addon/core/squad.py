"""SQUAD (Shoemake 1987): C1 spherical cubic interpolation through K keys.

Segment ``i`` from key ``q_i`` to ``q_{i+1}``, local parameter ``u ∈ [0, 1]``::

    squad(u) = slerp(slerp(q_i, q_{i+1}, u), slerp(a_i, b_{i+1}, u), 2u(1 − u))

with an outgoing control ``a_i`` and an incoming control ``b_{i+1}`` per segment.
Its velocity at ``u = 0`` is ``q_i (L_i + 2 log(q_i⁻¹ a_i))`` and at ``u = 1`` is
``q_{i+1} (L_i − 2 log(q_{i+1}⁻¹ b_{i+1}))``, with ``L_i = log(q_i⁻¹ q_{i+1})``.

Uneven key times: the tangent formula
-------------------------------------
Choose one angular velocity ``ω_i`` (per frame, in the same log units) at every key
and solve both controls from it, so both sides of the key move at ``ω_i`` per frame
and the curve is C1 *in time* whatever the spacing ``h_i = t_{i+1} − t_i``::

    a_i = q_i exp((ω_i h_i − L_i) / 2)        b_i = q_i exp((L_{i−1} − ω_i h_{i−1}) / 2)

The velocity itself is the chord over both neighbouring intervals,
``ω_i = (L_{i−1} + L_i) / (h_{i−1} + h_i)``, and ``ω = L/h`` at the end keys. Why this
one: with even spacing it gives ``a_i = b_i = q_i exp(−(L_i + log(q_i⁻¹ q_{i−1}))/4)``,
which is Shoemake's control point exactly; it is also the only velocity that a single
shared control per key could make C1. Codes that keep Shoemake's single control and
only rescale the log terms by ratios of intervals (numpy-quaternion's ``squad``)
are not C1 in time, and at a knot where a 1-frame interval with a large turn meets
a 19-frame one they even reverse direction (moble/quaternionic issue 41).

Shoemake's SQUAD, unlimited, is the default: on evenly spaced keys the result is
classic SQUAD whatever the chords. It can overshoot: where neighbouring chords
differ much in length or direction (a fast 1-frame turn next to a slow 19-frame
one, a pan that reverses), the tangent carries the motion past the key and the
curve turns back (a loop). ``clamp=True`` ("Clamp Overshoot" in the bake settings,
as Blender's Auto Clamped handles against Auto) limits the tangent at interior
keys, in the manner of Fritsch–Carlson's monotone cubic:

1. no backward start: if ``ω_i`` has a negative component along a neighbouring
   chord ``L_j``, that component is removed (if the other chord then gets a negative
   one too, ``ω_i = 0``);
2. no overshoot: ``‖ω_i‖ h_j ≤ 2 ‖L_j‖`` for both neighbours. The Euclidean analogue
   of SQUAD is the cubic Hermite curve, which is monotone when both end tangents are
   at most twice the chord (``m0² + m1² ≤ 9``).

Neither limit acts on evenly spaced keys whose consecutive chords differ by less
than a factor 3 in length and by less than 90° in direction, so there the clamped
curve is Shoemake's SQUAD too; it stays C1 in time either way.
"""

import numpy as np

from .algebra import exp, multiply, conjugate

__all__ = ["squad_controls", "knot_velocities"]


def _log_vec(r):
    """Vector part of ``log r`` for unit ``r`` with ``w ≥ 0``: axis times half angle."""
    v = r[..., 1:]
    vn = np.linalg.norm(v, axis=-1)
    ang = np.arctan2(vn, r[..., 0])
    scale = np.where(vn > 0, ang / np.where(vn > 0, vn, 1.0), 1.0)
    return v * scale[..., None]


def knot_velocities(keys, key_times, clamp=False, logs=None):
    """Angular velocity ``ω`` at every key (``clamp``: limited as in the module docstring).

    Parameters
    ----------
    keys : ndarray, shape (K, 4), unit and sign-continuous, K ≥ 2
    key_times : ndarray, shape (K,), strictly increasing
    clamp : bool, apply the two overshoot limits
    logs : ndarray, shape (K−1, 3), optional
        The chord logs to use instead of the short ones (segments wound past half a
        turn, :mod:`addon.core.turns`).

    Returns
    -------
    L : ndarray, shape (K−1, 3), chord logs ``log(q_i⁻¹ q_{i+1})`` (vector part)
    omega : ndarray, shape (K, 3), per frame
    """
    h = np.diff(key_times)
    L = _log_vec(multiply(conjugate(keys[:-1]), keys[1:])) if logs is None else logs
    omega = np.empty((len(keys), 3))
    omega[0] = L[0] / h[0]
    omega[-1] = L[-1] / h[-1]
    if len(keys) > 2:
        Lp, Ln, hp, hn = L[:-1], L[1:], h[:-1, None], h[1:, None]
        w = (Lp + Ln) / (hp + hn)
        if not clamp:
            omega[1:-1] = w
            return L, omega
        lp = np.linalg.norm(Lp, axis=-1, keepdims=True)
        ln = np.linalg.norm(Ln, axis=-1, keepdims=True)
        ep = np.where(lp > 0, Lp / np.where(lp > 0, lp, 1.0), 0.0)
        en = np.where(ln > 0, Ln / np.where(ln > 0, ln, 1.0), 0.0)
        # 1. no backward start along either chord (at most one can be violated).
        for e, other in ((ep, en), (en, ep)):
            back = np.sum(w * e, -1, keepdims=True)
            fixed = w - back * e
            still = np.sum(fixed * other, -1, keepdims=True) < 0
            w = np.where(back < 0, np.where(still, 0.0, fixed), w)
        # 2. no overshoot: |ω| h ≤ 2 |L| on both sides.
        cap = 2.0 * np.minimum(lp / hp, ln / hn)
        wn = np.linalg.norm(w, axis=-1, keepdims=True)
        w = np.where(wn > cap, w * (cap / np.where(wn > 0, wn, 1.0)), w)
        omega[1:-1] = w
    return L, omega


def squad_controls(keys, key_times, clamp=False, logs=None):
    """Outgoing controls ``a_i`` (K−1, 4) and incoming controls ``b_{i+1}`` (K−1, 4)
    (``logs``: as for :func:`knot_velocities`)."""
    h = np.diff(key_times)[:, None]
    L, omega = knot_velocities(keys, key_times, clamp, logs)
    pure = np.zeros((len(L), 4))
    pure[:, 1:] = (omega[:-1] * h - L) / 2
    a = multiply(keys[:-1], exp(pure))
    pure[:, 1:] = (L - omega[1:] * h) / 2
    b = multiply(keys[1:], exp(pure))
    return a, b
