"""Quaternions as rotations (Lust 2001, section 3): rotate, matrices, axis-angle, angles.

Unit quaternions ``q`` and ``−q`` are the same rotation; functions that return a
quaternion pick ``w ≥ 0`` where they have to choose.
"""

import numpy as np

from ._checks import as_quaternions, as_unit_quaternions, as_vectors, as_times, vector_norm, unit_and_norm
from .algebra import multiply, conjugate

__all__ = ["rotate", "to_matrix", "from_matrix", "from_axis_angle", "to_axis_angle",
           "angle_between", "make_continuous", "look_at"]


def rotate(q, v):
    """Rotate vectors: the vector part of ``q · [0, v] · q*`` (§3), with ``q`` normalized.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    v : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape broadcast(q[..., 0], v[..., 0]) + (3,)
    """
    q = as_unit_quaternions(q)
    v = as_vectors(v)
    w = q[..., :1]
    u = q[..., 1:]
    # q v q* expanded: v + 2w (u × v) + 2 u × (u × v)
    uv = np.cross(u, v)
    return v + 2.0 * (w * uv + np.cross(u, uv))


def to_matrix(q):
    """Rotation matrix of ``q`` (§3.3), acting on column vectors. Shape ``(..., 3, 3)``."""
    q = as_unit_quaternions(q)
    w, x, y, z = np.moveaxis(q, -1, 0)
    m = np.empty(q.shape[:-1] + (3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y - w * z)
    m[..., 0, 2] = 2 * (x * z + w * y)
    m[..., 1, 0] = 2 * (x * y + w * z)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z - w * x)
    m[..., 2, 0] = 2 * (x * z - w * y)
    m[..., 2, 1] = 2 * (y * z + w * x)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def from_matrix(m):
    """Unit quaternion (``w ≥ 0``) of the rotation in a matrix with positive determinant.

    As Blender's ``Matrix.to_quaternion``: the columns are normalized first (so a
    scaled, column-scaled or sheared ``matrix_world.to_3x3()`` gives its rotation),
    then the pivot is chosen as Blender chooses it (Mike Day's method: by the signs
    of the diagonal, so no division by a small number occurs near 180° turns). On a
    sheared matrix the normalized columns are not orthogonal and the pivot decides
    which rotation is read; following Blender's choice keeps the two in agreement.

    Parameters
    ----------
    m : array_like, shape (..., 3, 3)
        Columns are the images of the x, y, z axes; the determinant must be
        positive. A reflection (negative determinant) or a singular matrix raises
        ``ValueError``.

    Returns
    -------
    ndarray, shape (..., 4)
    """
    m = np.asarray(m, dtype=np.float64)
    if m.ndim < 2 or m.shape[-2:] != (3, 3):
        raise ValueError(f"m must have shape (..., 3, 3), got shape {m.shape}")
    if not np.isfinite(m).all():
        raise ValueError("m is not finite")
    cols = np.linalg.norm(m, axis=-2, keepdims=True)                  # (..., 1, 3)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel_det = np.linalg.det(m) / np.prod(cols[..., 0, :], axis=-1)  # 1 for a rotation
    bad = ~(rel_det > 1e-12)
    if bad.any():
        i = int(np.argmax(np.ravel(bad)))
        idx = np.unravel_index(i, bad.shape)
        where = f"m[{', '.join(map(str, idx))}]" if bad.ndim else "m"
        det = float(np.ravel(np.linalg.det(m))[i])
        what = "a reflection" if det < 0 else "singular"
        raise ValueError(f"{where} has determinant {det:g} ({what}): from_matrix accepts matrices "
                         "with positive determinant (a rotation, possibly scaled or sheared)")
    m = m / cols
    m00, m11, m22 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    # Day's pivot choice, as Blender's mat3_normalized_to_quat_fast.
    pivot = np.where(m22 < 0, np.where(m00 > m11, 1, 2), np.where(m00 < -m11, 3, 0))
    trace = np.choose(pivot, [1 + m00 + m11 + m22, 1 + m00 - m11 - m22,
                              1 - m00 + m11 - m22, 1 - m00 - m11 + m22])
    s = 2.0 * np.sqrt(np.maximum(trace, 1e-300))
    a = m[..., 2, 1] - m[..., 1, 2]
    b = m[..., 0, 2] - m[..., 2, 0]
    c = m[..., 1, 0] - m[..., 0, 1]
    d = m[..., 0, 1] + m[..., 1, 0]
    e = m[..., 0, 2] + m[..., 2, 0]
    f = m[..., 1, 2] + m[..., 2, 1]
    quarter = 0.25 * s * s
    rows = [np.stack([quarter, a, b, c], -1),      # pivot w
            np.stack([a, quarter, d, e], -1),      # pivot x
            np.stack([b, d, quarter, f], -1),      # pivot y
            np.stack([c, e, f, quarter], -1)]      # pivot z
    q = np.choose(pivot[..., None], rows) / s[..., None]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def from_axis_angle(axis, angle):
    """Quaternion ``[cos(θ/2), n sin(θ/2)]`` turning ``angle`` radians about ``axis``.

    The axis need not be unit length but must not be zero. Positive angles turn
    counter-clockwise looking down the axis (right-hand rule, §3).

    Parameters
    ----------
    axis : array_like, shape (..., 3)
    angle : array_like, shape (...)

    Returns
    -------
    ndarray, shape broadcast(axis[..., 0], angle) + (4,)
    """
    axis = as_vectors(axis, "axis")
    angle = as_times(angle, "angle")
    unit, n = unit_and_norm(axis)
    if (n == 0).any():
        raise ValueError("axis has zero length")
    half = 0.5 * angle
    unit, half = np.broadcast_arrays(unit, half[..., None])
    return np.concatenate([np.cos(half[..., :1]), np.sin(half) * unit], axis=-1)


def to_axis_angle(q):
    """Axis and angle of ``q``: the angle lies in ``[0, π]`` (``q`` and ``−q`` agree).

    The identity rotation returns axis ``(0, 1, 0)`` and angle 0, as Blender's
    axis-angle default does.

    Returns
    -------
    axis : ndarray, shape (..., 3), unit length
    angle : ndarray, shape (...)
    """
    q = as_unit_quaternions(q)
    q = np.where(q[..., :1] < 0, -q, q)
    unit, vn = unit_and_norm(q[..., 1:])
    angle = 2.0 * np.arctan2(vn, q[..., 0])
    axis = np.where((vn > 0)[..., None], unit, np.array([0.0, 1.0, 0.0]))
    return axis, angle


def angle_between(a, b):
    """Rotation angle in radians, in ``[0, π]``, of ``a⁻¹ · b``; ``q`` and ``−q`` are 0 apart.

    Computed as ``2 atan2(‖v‖, |w|)`` of the relative quaternion, which stays
    accurate for tiny angles where ``2 arccos(|a·b|)`` loses half its digits.
    Shape ``broadcast(a, b)[..., 0]``.
    """
    a = as_unit_quaternions(a, "a")
    b = as_unit_quaternions(b, "b")
    r = multiply(conjugate(a), b)
    return 2.0 * np.arctan2(vector_norm(r[..., 1:]), np.abs(r[..., 0]))


def make_continuous(qs):
    """Flip signs along axis −2 so that consecutive quaternions have ``dot ≥ 0``.

    The first quaternion keeps its sign; each later one is negated where that
    brings it into the hemisphere of its predecessor. The rotations are unchanged.

    Parameters
    ----------
    qs : array_like, shape (..., N, 4)

    Returns
    -------
    ndarray, shape (..., N, 4)
    """
    qs = as_quaternions(qs, "qs")
    if qs.ndim < 2:
        raise ValueError(f"qs must have shape (..., N, 4), got shape {qs.shape}")
    d = np.einsum("...i,...i->...", qs[..., 1:, :], qs[..., :-1, :])
    flips = np.where(d < 0, -1.0, 1.0)
    signs = np.concatenate([np.ones(qs.shape[:-2] + (1,)), np.cumprod(flips, axis=-1)], axis=-1)
    return qs * signs[..., None]


def look_at(forward, up=(0.0, 0.0, 1.0)):
    """Orientation of a camera (looking along local −Z, local +Y up) facing ``forward``.

    The horizon stays level: local X is perpendicular to ``up``. Looking straight
    along ``−up`` gives the identity (as Blender's ``to_track_quat('-Z', 'Y')``), and
    straight along ``up`` gives local +Y along world +Y.

    Parameters
    ----------
    forward : array_like, shape (..., 3), not zero
    up : array_like, shape (3,)

    Returns
    -------
    ndarray, shape (..., 4)
    """
    f, n = unit_and_norm(as_vectors(forward, "forward"))
    if (n == 0).any():
        raise ValueError("forward has zero length: the target is at the camera's position")
    u, un = unit_and_norm(as_vectors(up, "up"))
    if (un == 0).any():
        raise ValueError("up has zero length")
    x = np.cross(f, u)
    xn = np.linalg.norm(x, axis=-1, keepdims=True)
    along_up = np.sum(f * u, axis=-1, keepdims=True) > 0
    x = np.where(xn > 1e-12, x / np.where(xn > 1e-12, xn, 1.0),
                 np.where(along_up, [-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]))
    z = -f
    y = np.cross(z, x)
    return from_matrix(np.stack([x, y, z], axis=-1))
