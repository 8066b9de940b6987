"""Quaternion algebra (Lust 2001, section 2): products, conjugate, norm, exp, log, powers.

Quaternions are scalar-first ``(w, x, y, z)`` float64 arrays of shape ``(..., 4)``;
every function broadcasts over the leading axes like a numpy ufunc.
"""

import numpy as np

from ._checks import as_quaternions, as_unit_quaternions, as_times, vector_norm, unit_and_norm

__all__ = ["multiply", "conjugate", "norm", "normalize", "inverse", "dot", "exp", "log", "power"]


def multiply(a, b):
    """Hamilton product ``a · b``.

    ``[w1, v1]·[w2, v2] = [w1 w2 − v1·v2, v1 × v2 + w1 v2 + w2 v1]`` (Lust 2001, §2.2).
    As rotations, ``multiply(q2, q1)`` applies ``q1`` first, then ``q2`` (§3.1).

    Parameters
    ----------
    a, b : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape broadcast(a, b)
    """
    return hamilton(as_quaternions(a, "a"), as_quaternions(b, "b"))


def hamilton(a, b):
    """:func:`multiply` without validation, for callers that validated already."""
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ], axis=-1)


def conjugate(q):
    """``q* = [w, −v]`` (Definition 2). Shape ``(..., 4)``."""
    q = as_quaternions(q)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def norm(q):
    """Length ``‖q‖ = sqrt(w² + x² + y² + z²)`` (Definition 3). Shape ``(...)``."""
    q = as_quaternions(q)
    return vector_norm(q)


def normalize(q):
    """``q / ‖q‖``. Raises ``ValueError`` for a zero quaternion. Shape ``(..., 4)``."""
    return as_unit_quaternions(q)


def inverse(q):
    """``q⁻¹ = q* / ‖q‖²`` (Definition 4); for unit quaternions this is ``q*``.

    Raises ``ValueError`` for a zero quaternion, which has no inverse.
    """
    q = as_quaternions(q)
    n2 = np.einsum("...i,...i->...", q, q)
    if (n2 == 0).any():
        raise ValueError("q has zero norm and no inverse")
    return conjugate(q) / n2[..., None]


def dot(a, b):
    """Four-dimensional dot product ``w1 w2 + x1 x2 + y1 y2 + z1 z2``. Shape ``(...)``.

    For unit quaternions it is the cosine of half the rotation angle between them
    (up to the sign ambiguity of ``q`` and ``−q``).
    """
    a = as_quaternions(a, "a")
    b = as_quaternions(b, "b")
    return np.einsum("...i,...i->...", *np.broadcast_arrays(a, b))


def _split(q):
    """Scalar part, unit axis (0 for a real quaternion) and length of the vector part."""
    axis, vn = unit_and_norm(q[..., 1:])
    return q[..., 0], axis, vn


def exp(q):
    """Quaternion exponential ``e^[w, v] = e^w [cos‖v‖, v̂ sin‖v‖]``.

    For a pure quaternion ``[0, n θ]`` with unit ``n`` this is the unit quaternion
    ``[cos θ, n sin θ]`` of the polar form (§2.3), a rotation by ``2θ`` about ``n``.
    Shape ``(..., 4)``.
    """
    q = as_quaternions(q)
    w, axis, vn = _split(q)
    out = np.empty_like(q)
    ew = np.exp(w)
    out[..., 0] = ew * np.cos(vn)
    out[..., 1:] = (ew * np.sin(vn))[..., None] * axis
    return out


def log(q):
    """Quaternion logarithm ``ln q = [ln‖q‖, v̂ · atan2(‖v‖, w)]``, the inverse of :func:`exp`.

    For a unit quaternion ``[cos θ, n sin θ]`` it is the pure quaternion ``[0, n θ]``
    with ``θ`` in ``[0, π]``. A negative real quaternion has no unique axis; the x axis
    is returned then. Raises ``ValueError`` for a zero quaternion. Shape ``(..., 4)``.
    """
    q = as_quaternions(q)
    n = vector_norm(q)
    if (n == 0).any():
        raise ValueError("q has zero norm and no logarithm")
    w, axis, vn = _split(q)
    angle = np.arctan2(vn, w)
    out = np.zeros_like(q)
    out[..., 0] = np.log(n)
    safe = vn > 0
    out[..., 1:] = axis * np.where(safe, angle, 0.0)[..., None]
    real_negative = ~safe & (w < 0)
    out[..., 1] = np.where(real_negative, np.pi, out[..., 1])
    return out


def power(q, t):
    """``q^t = exp(t · ln q)``: for a unit quaternion, the rotation turned ``t`` times as far.

    ``q^t = ‖q‖^t [cos(tθ), n sin(tθ)]`` (§3.2). ``t`` broadcasts against ``q[..., 0]``.
    Raises ``ValueError`` for a zero quaternion.
    """
    lq = log(q)
    t = as_times(t, "t")
    return exp(lq * t[..., None])
