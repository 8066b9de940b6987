"""Angular-speed figures of sampled orientations (numpy only)."""

import numpy as np

from ._checks import as_unit_quaternions, as_times
from .algebra import multiply, conjugate

__all__ = ["angular_velocity", "speed_figures"]


def angular_velocity(qs, times):
    """World-frame angular velocity between consecutive samples, radians per frame.

    ``ω_k = 2 log(q_{k+1} q_k⁻¹) / (t_{k+1} − t_k)`` (vector part), sign-insensitive
    (``q`` and ``−q`` give the same result).

    Parameters
    ----------
    qs : array_like, shape (n, 4)
    times : array_like, shape (n,), strictly increasing

    Returns
    -------
    ndarray, shape (n − 1, 3)
    """
    q = as_unit_quaternions(qs, "qs")
    t = as_times(times)
    if q.ndim != 2 or t.shape != (len(q),):
        raise ValueError(f"qs (n, 4) and times (n,) must match, got {q.shape} and {t.shape}")
    dt = np.diff(t)
    if (dt <= 0).any():
        raise ValueError(f"times must be strictly increasing: times[{int(np.argmax(dt <= 0)) + 1}]")
    r = multiply(q[1:], conjugate(q[:-1]))
    r = np.where(r[:, :1] < 0, -r, r)
    vn = np.linalg.norm(r[:, 1:], axis=1)
    ang = 2.0 * np.arctan2(vn, r[:, 0])
    axis = np.where(vn[:, None] > 0, r[:, 1:] / np.where(vn > 0, vn, 1.0)[:, None], 0.0)
    return axis * (ang / dt)[:, None]


def speed_figures(qs, times):
    """Angular-speed summary of a sampled flight, in degrees per frame.

    Returns
    -------
    dict with ``peak`` and ``mean`` speed (°/frame), ``peak_frame`` (the time where the
    peak interval starts), ``speed_cv`` (standard deviation over mean: 0 is perfectly
    even), and ``max_jump``, the largest change of angular velocity between
    consecutive intervals (°/frame per frame): where it spikes, the motion jerks.
    """
    t = as_times(times)
    w = angular_velocity(qs, t)
    speed = np.degrees(np.linalg.norm(w, axis=1))
    jumps = np.degrees(np.linalg.norm(np.diff(w, axis=0), axis=1))
    k = int(np.argmax(speed))
    mean = float(speed.mean())
    return {
        "peak": float(speed[k]),
        "peak_frame": float(t[k]),
        "mean": mean,
        "speed_cv": float(speed.std() / mean) if mean > 0 else 0.0,
        "max_jump": float(jumps.max()) if len(jumps) else 0.0,
    }
