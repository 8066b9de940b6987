"""Helpers for measuring sampled flights in tests: angular velocity by differences."""

import numpy as np

from addon import core


def log_vec(r):
    """Vector part of log r (axis × half angle), for unit r, sign-insensitive."""
    r = np.where(r[..., :1] < 0, -r, r)
    vn = np.linalg.norm(r[..., 1:], axis=-1)
    ang = np.arctan2(vn, r[..., 0])
    return r[..., 1:] * np.where(vn > 0, ang / np.where(vn > 0, vn, 1), 1)[..., None]


def body_velocity(qa, qb, dt):
    """Body-frame angular velocity (rad/frame, 3-vector) taking qa to qb in dt."""
    return 2.0 * log_vec(core.multiply(core.conjugate(qa), qb)) / dt


def knot_jumps(keys, key_times, method, eps=1e-4, clamp=False):
    """|ω_right − ω_left| at every interior key, and the speeds there.

    One-sided second-order differences of v(s) = 2 log(q(t_k)⁻¹ q(t_k + s)):
    ω ≈ (4 v(±e) − v(±2e)) / (±2e), so a smooth curve shows no O(e) error.
    """
    kt = np.asarray(key_times, float)
    e = eps * np.diff(kt).min()
    jumps, speeds = [], []
    for tk in kt[1:-1]:
        q = core.sample(keys, kt, tk + e * np.array([-2, -1, 0, 1, 2]), method, clamp)
        v = 2.0 * log_vec(core.multiply(core.conjugate(q[2]), q))
        wl = (4 * v[1] - v[0]) / (-2 * e)
        wr = (4 * v[3] - v[4]) / (2 * e)
        jumps.append(np.linalg.norm(wr - wl))
        speeds.append(max(np.linalg.norm(wl), np.linalg.norm(wr)))
    return np.array(jumps), np.array(speeds)


def turn(keys_axes_deg):
    """Chain of relative turns [(axis, degrees), ...] from identity, as keys."""
    q = [np.array([1.0, 0, 0, 0])]
    for axis, deg in keys_axes_deg:
        q.append(core.multiply(q[-1], core.from_axis_angle(axis, np.radians(deg))))
    return np.array(q)
