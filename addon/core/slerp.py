"""Spherical linear interpolation (Shoemake 1985; Dam, Koch, Lillholm 1998)."""

import numpy as np

from ._checks import as_unit_quaternions, as_times
from ._tracks import great_circle

__all__ = ["slerp"]


def slerp(q0, q1, t):
    """Spherical linear interpolation along the shorter arc from ``q0`` to ``q1``.

    ``slerp(q0, q1, t) = cos(tθ) q0 + sin(tθ) p``, the great circle through ``q0`` and
    ``q1`` at constant angular speed, where ``q1`` is first negated if ``q0·q1 < 0``
    (``q`` and ``−q`` are the same rotation, and the negated one is nearer).

    Rules:

    - inputs are normalized; a zero or non-finite quaternion raises ``ValueError``;
    - ``t = 0`` gives ``q0`` and ``t = 1`` gives (the possibly negated) ``q1``, exactly;
    - identical, nearly identical and opposite (180° apart) rotations give finite
      unit results: the angle comes from ``atan2``, never ``arccos`` near 1, and no
      division by ``sin θ`` occurs;
    - ``t`` outside ``[0, 1]`` extrapolates along the same great circle.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
    t : array_like, shape (...)
        Broadcasts against ``q0[..., 0]`` and ``q1[..., 0]``.

    Returns
    -------
    ndarray, shape broadcast(q0[..., 0], q1[..., 0], t) + (4,)
    """
    q0 = as_unit_quaternions(q0, "q0")
    q1 = as_unit_quaternions(q1, "q1")
    t = as_times(t, "t")
    q0, q1 = np.broadcast_arrays(q0, q1)
    q1 = np.where(np.einsum("...i,...i->...", q0, q1)[..., None] < 0, -q1, q1)
    p, theta = great_circle(q0, q1)
    phi = (t * theta)[..., None]
    out = np.cos(phi) * q0 + np.sin(phi) * p
    out = np.where((t == 0)[..., None], q0, out)
    return np.where((t == 1)[..., None], q1, out)
