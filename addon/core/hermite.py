"""Bezier keys of a quaternion curve and a model of how Blender evaluates them (numpy only).

A key at ``t_i`` with value ``v_i`` (per channel) gets a left handle
``(t_i − λᴸ_i h_{i−1}/3, v_i − sᴸ_i λᴸ_i h_{i−1}/3)`` and a right handle
``(t_i + λᴿ_i h_i/3, v_i + sᴿ_i λᴿ_i h_i/3)``, ``h`` the neighbouring intervals (the
one interval there is at the end keys) and ``s`` the exact ``dq/dt`` on either side.
With ``λ = 1`` the handles sit a third of the interval away, the Bezier segment's
frame is linear in its parameter and each channel is exactly the cubic Hermite
curve with those end slopes. Any ``λ`` keeps the slope, so a key whose two slopes
agree is C1 whatever its ``λ``s (Blender's ALIGNED handles); ``λ`` only changes how
far the slope reaches into the segment, which the sparse fit uses.

Blender interpolates each channel's Bezier segment (solving the frame cubic for the
parameter, then the value cubic) from float32 keys, and normalizes the quaternion
when it builds the matrix. :func:`evaluate` models that; the bake measures the
written curves with Blender's own ``fcurve.evaluate`` in the end.
"""

import numpy as np

__all__ = ["BezierKeys", "bezier_keys", "evaluate", "segment_values"]


def _f32(a):
    return np.asarray(a, dtype=np.float32).astype(np.float64)


class BezierKeys:
    """Key frames ``x`` (n,), values ``y`` (n, C) and handles, float32-rounded as stored.

    ``lx``, ``ly``: left handles (n,), (n, C); ``rx``, ``ry``: right handles.
    """

    def __init__(self, x, y, lx, ly, rx, ry):
        self.x, self.y, self.lx, self.ly, self.rx, self.ry = x, y, lx, ly, rx, ry


def bezier_keys(times, values, slope_left, slope_right, lam_left=1.0, lam_right=1.0):
    """Bezier keys along the exact slopes (see the module docstring), float32-rounded.

    Parameters
    ----------
    times : array_like, shape (n,), strictly increasing, n ≥ 1
    values, slope_left, slope_right : array_like, shape (n, C), per frame
    lam_left, lam_right : float or array_like, shape (n,), handle lengths in thirds of
        the neighbouring interval; their sum at the two ends of a segment must stay
        at most 3 (Blender shortens overlapping handles otherwise)

    Returns
    -------
    BezierKeys
    """
    t = np.asarray(times, dtype=np.float64)
    v = np.asarray(values, dtype=np.float64)
    n = len(t)
    h = np.diff(t)
    one = h[:1] if n > 1 else np.ones(1)
    dl = np.concatenate([one, h]) / 3.0 * np.broadcast_to(lam_left, (n,))
    dr = np.concatenate([h, h[-1:] if n > 1 else one]) / 3.0 * np.broadcast_to(lam_right, (n,))
    sl, sr = np.asarray(slope_left, dtype=np.float64), np.asarray(slope_right, dtype=np.float64)
    return BezierKeys(_f32(t), _f32(v), _f32(t - dl), _f32(v - sl * dl[:, None]),
                      _f32(t + dr), _f32(v + sr * dr[:, None]))


def _bezier(p0, p1, p2, p3, s):
    r = 1.0 - s
    return r * r * (r * p0 + 3.0 * s * p1) + s * s * (3.0 * r * p2 + s * p3)


def _bezier_ds(p0, p1, p2, p3, s):
    r = 1.0 - s
    return 3.0 * (r * r * (p1 - p0) + 2.0 * r * s * (p2 - p1) + s * s * (p3 - p2))


def segment_values(px, py, t):
    """Bezier segments at times ``t``: solve the frame cubic for the parameter, then the values.

    ``px`` is the four frame control points ``(x0, x1, x2, x3)``, arrays that broadcast
    against ``t``; ``py`` the four value control points, broadcasting against
    ``t[..., None]`` (a trailing channel axis). The frame cubic must be monotone
    (``x0 ≤ x1 ≤ x2 ≤ x3``, as handles of at most the interval make it).

    Returns
    -------
    ndarray, shape broadcast(t, px)[..., None] with py's channels
    """
    x0, x1, x2, x3 = px
    tc = np.clip(t, x0, x3)
    s = np.clip((tc - x0) / (x3 - x0), 0.0, 1.0)
    eps = 1e-12 * max(1.0, float(np.max(np.abs(x3))))
    for _ in range(8):                      # Newton, from the linear guess (exact for λ = 1)
        f = _bezier(x0, x1, x2, x3, s) - tc
        if np.max(np.abs(f)) <= eps:
            break
        d = _bezier_ds(x0, x1, x2, x3, s)
        s = np.clip(s - f / np.where(d > 0, d, 1.0), 0.0, 1.0)
    return _bezier(*py, s[..., None])


def evaluate(keys, t):
    """Per-channel Bezier values of ``keys`` at times ``t`` (m,), as Blender's F-curves.

    Times outside the keys hold the end values (constant extrapolation).

    Returns
    -------
    ndarray, shape (m, C), not normalized (Blender normalizes when it builds the matrix)
    """
    x = keys.x
    t = np.asarray(t, dtype=np.float64)
    if len(x) == 1:
        return np.repeat(keys.y, len(t), axis=0)
    j = np.clip(np.searchsorted(x, t, side="right") - 1, 0, len(x) - 2)
    return segment_values((x[j], keys.rx[j], keys.lx[j + 1], x[j + 1]),
                          (keys.y[j], keys.ry[j], keys.ly[j + 1], keys.y[j + 1]), t)
