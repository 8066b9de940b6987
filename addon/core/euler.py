"""Euler angles with exactly Blender's meaning of its six rotation orders.

Angles are always the ``(x, y, z)`` triple, as in ``mathutils.Euler``, whatever the
order. The order names the sequence of turns about the parent (global) axes:
``'XYZ'`` turns about X first, then Y, then Z, so its matrix is ``Rz · Ry · Rx``.
The conversion back follows Blender's ``mat3_normalized_to_eulO`` (Shoemake,
Graphics Gems IV) and ``compatible_eul``: of the two Euler triples that give the same
matrix, Blender keeps the one with the smaller sum of absolute angles, or, with a
``compatible`` reference, the one closest to it after 360° wraps.
"""

import numpy as np

from ._checks import as_unit_quaternions, as_vectors
from .algebra import multiply
from .rotation import to_matrix

__all__ = ["ORDERS", "from_euler", "to_euler"]

# Axis sequence (first, second, third turn) and permutation parity, as Blender's
# rotOrders table in blenlib/intern/math_rotation.cc.
_ORDER_INFO = {
    "XYZ": ((0, 1, 2), False), "XZY": ((0, 2, 1), True), "YXZ": ((1, 0, 2), True),
    "YZX": ((1, 2, 0), False), "ZXY": ((2, 0, 1), False), "ZYX": ((2, 1, 0), True),
}
ORDERS = tuple(_ORDER_INFO)

# Below this |cos| of the middle angle Blender treats the matrix as gimbal locked and
# sets the third angle to 0 (EULER_HYPOT_EPSILON in math_rotation.cc, see #116880).
_HYPOT_EPSILON = 0.0000375


def _order(order):
    if order not in _ORDER_INFO:
        raise ValueError(f"unknown Euler order {order!r}: use one of {', '.join(ORDERS)}")
    return _ORDER_INFO[order]


def from_euler(angles, order="XYZ"):
    """Quaternion of Blender Euler angles.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        ``(x, y, z)`` angles in radians.
    order : {'XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX'}
        Sequence of the turns about the parent axes; ``'XYZ'`` means X first.

    Returns
    -------
    ndarray, shape (..., 4), unit quaternions
    """
    axes, _ = _order(order)
    angles = as_vectors(angles, "angles")
    q = None
    for axis in axes:                        # the first turn is applied first: q = q3 q2 q1
        half = 0.5 * angles[..., axis]
        qa = np.zeros(angles.shape[:-1] + (4,))
        qa[..., 0] = np.cos(half)
        qa[..., 1 + axis] = np.sin(half)
        q = qa if q is None else multiply(qa, q)
    return q


def _two_solutions(m, axes, parity):
    i, j, k = axes
    cy = np.hypot(m[..., i, i], m[..., j, i])
    e1 = np.empty(m.shape[:-2] + (3,))
    e2 = np.empty_like(e1)
    e1[..., i] = np.arctan2(m[..., k, j], m[..., k, k])
    e1[..., j] = np.arctan2(-m[..., k, i], cy)
    e1[..., k] = np.arctan2(m[..., j, i], m[..., i, i])
    e2[..., i] = np.arctan2(-m[..., k, j], -m[..., k, k])
    e2[..., j] = np.arctan2(-m[..., k, i], -cy)
    e2[..., k] = np.arctan2(-m[..., j, i], -m[..., i, i])
    locked = cy <= _HYPOT_EPSILON
    if locked.any():
        g = np.empty_like(e1)
        g[..., i] = np.arctan2(-m[..., j, k], m[..., j, j])
        g[..., j] = np.arctan2(-m[..., k, i], cy)
        g[..., k] = 0.0
        e1 = np.where(locked[..., None], g, e1)
        e2 = np.where(locked[..., None], g, e2)
    if parity:
        e1, e2 = -e1, -e2
    return e1, e2


def _compatible(eul, old):
    """Blender's ``compatible_eul``: wrap each angle by 360° towards ``old``."""
    two_pi = 2.0 * np.pi
    d = eul - old
    eul = np.where(d > np.pi, eul - np.floor(d / two_pi + 0.5) * two_pi, eul)
    eul = np.where(d < -np.pi, eul + np.floor(-d / two_pi + 0.5) * two_pi, eul)
    d = eul - old
    out = eul.copy()
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        big = ((np.abs(d[..., i]) > np.pi) & (np.abs(d[..., j]) < np.pi / 2)
               & (np.abs(d[..., k]) < np.pi / 2))
        out[..., i] = np.where(big, out[..., i] - np.sign(d[..., i]) * two_pi, out[..., i])
    return out


def to_euler(q, order="XYZ", compatible=None):
    """Blender Euler angles of quaternions, as ``mathutils.Quaternion.to_euler``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    order : {'XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX'}
    compatible : array_like, shape (..., 3), optional
        Reference Euler triple (radians): the result is the equivalent triple
        closest to it, so a sequence of keys converted each against the one before
        stays free of 360° jumps, as Blender's keying does.

    Returns
    -------
    ndarray, shape (..., 3), ``(x, y, z)`` in radians
    """
    axes, parity = _order(order)
    m = to_matrix(as_unit_quaternions(q))
    e1, e2 = _two_solutions(m, axes, parity)
    if compatible is None:
        d1 = np.abs(e1).sum(-1)
        d2 = np.abs(e2).sum(-1)
    else:
        old = as_vectors(compatible, "compatible")
        e1 = _compatible(e1, old)
        e2 = _compatible(e2, old)
        d1 = np.abs(e1 - old).sum(-1)
        d2 = np.abs(e2 - old).sum(-1)
    return np.where((d1 > d2)[..., None], e2, e1)
