"""Turns past half a turn: segments that follow the turn the user's animation made.

A unit quaternion ``q`` and ``−q`` are one rotation, so two key poses alone say only
the short way from one to the other (at most 180°). A *segment turn* says more: the
rotation vector ``m`` (radians, axis times angle, in the segment's start key's own
axes) that the user's animation turned from key ``i`` to key ``i + 1``, full
revolutions included (a heading keyed 0°, 360°, 720° turns ``2π`` about its axis per
segment although the poses are the same).

Where ``‖m‖ > π`` (:data:`LONG_TURN`), the segment's log ``L_i`` (the half-angle
vector with ``q_{i+1} = q_i exp(L_i)``, see :mod:`addon.core.squad`) is not the short
one but the log of ``q_i⁻¹ q_{i+1}`` nearest to ``m / 2``: the segment's own axis
``n`` and the angle ``φ₀ + kπ`` (``φ₀`` the short half angle, ``k`` a whole number,
negative for the other direction), so the pose at the segment's end is kept exactly
and the turn goes the user's way, as far as the user's. Where the two poses are the
same rotation up to float32 rounding (``φ₀ < 10⁻⁵``) the axis is the turn's own. The
keys' signs then follow the winding (a 360° segment ends on ``−q``), and every later
key continues from there. SLERP is ``q_i exp(u L_i)``; SQUAD keeps Shoemake's
tangents at the keys (``ω_i`` from the wound logs), and its control track ``a_i →
b_{i+1}`` is wound the same way (the log of ``a_i⁻¹ b_{i+1}`` nearest to
``L_i − X_i + Y_i``, where ``a_i = q_i exp(X_i)``, ``b_{i+1} = q_{i+1} exp(Y_i)``).

Segments whose turn is at most ``π`` (or that have none) are exactly as without turns.

Limit: Shoemake's tangents stay, and where consecutive segments turn several revolutions
each about very different axes within a few frames, they can put a control a whole
revolution from its key; SQUAD's outer slerp then folds (random flights with up to two
revolutions per segment on random axes: none of 600; with three: 9 of 600). SLERP, and
any spin about one axis, are unaffected. :func:`long_turn_detours` finds the segments of a
sampled curve that travel half a turn more or less than their turn (the bake warns of them).
"""

import numpy as np

from .algebra import hamilton

__all__ = ["LONG_TURN", "DETOUR", "as_turns", "nearest_log", "wind_keys", "wound_track", "control_logs",
           "long_turn_detours", "segment_detours"]

# Segments whose measured turn is longer than this (radians) follow it.
LONG_TURN = np.pi
# A long-turn segment whose curve travels this much more or less than the turn (radians) is said.
DETOUR = np.pi
# Steps between samples below which a sampled curve's travel is its own (a quarter turn).
_RESOLVED = 0.5 * np.pi
# Below this short half angle two poses are one rotation up to float32 rounding.
_SAME_POSE = 1e-5


def as_turns(turns, n_keys):
    """Validate segment turns: None, or finite (K−1, 3) rotation vectors. Returns ndarray or None."""
    if turns is None:
        return None
    arr = np.asarray(turns, dtype=np.float64)
    want = (max(n_keys - 1, 0), 3)
    if arr.shape != want:
        raise ValueError(f"turns must have shape {want} (one rotation vector per segment), got shape {arr.shape}")
    bad = ~np.isfinite(arr).all(axis=-1)
    if bad.any():
        raise ValueError(f"turns[{int(np.argmax(bad))}] is not finite")
    return arr


def nearest_log(r, m, period):
    """The log ``L`` (…, 3) of ``r`` nearest to ``m`` (…, 3), half-angle units.

    ``period`` ``π``: ``exp(L) = ±r`` (the rotation of ``r``); ``2π``: ``exp(L) = r``
    exactly (that quaternion). Candidates are ``n (φ₀ + k·period)`` on the axis ``n`` of
    ``r``; where ``r`` is ``±1`` up to rounding the axis is ``m``'s.
    """
    r = np.asarray(r, dtype=np.float64)
    m = np.asarray(m, dtype=np.float64)
    if period == np.pi:
        r = np.where(r[..., :1] < 0, -r, r)
    v = r[..., 1:]
    vn = np.linalg.norm(v, axis=-1)
    phi0 = np.arctan2(vn, r[..., 0])
    mn = np.linalg.norm(m, axis=-1)
    m_axis = np.where(mn[..., None] > 0, m / np.where(mn > 0, mn, 1.0)[..., None], [1.0, 0.0, 0.0])
    # r = ±1 (or 0 half angle mod π): the axis is free, take the turn's own
    free = np.minimum(np.abs(phi0), np.abs(np.pi - phi0)) < _SAME_POSE
    axis = np.where(free[..., None], m_axis, v / np.where(vn > 0, vn, 1.0)[..., None])
    base = np.where(free & (phi0 > 0.5 * np.pi), np.pi, np.where(free, 0.0, phi0))
    k = np.round((np.sum(m * axis, axis=-1) - base) / period)
    return axis * (base + k * period)[..., None]


_CONJ = np.array([1.0, -1.0, -1.0, -1.0])


def _short_logs(q, c):
    """Half-angle log of ``q⁻¹ c`` (…, 3), ``q · c ≥ 0`` assumed (the short one)."""
    r = hamilton(q * _CONJ, c)
    v = r[..., 1:]
    vn = np.linalg.norm(v, axis=-1)
    ang = np.arctan2(vn, r[..., 0])
    return v * np.where(vn > 0, ang / np.where(vn > 0, vn, 1.0), 1.0)[..., None]


def wind_keys(q, turns):
    """Keys re-signed along the turns and each segment's log.

    Parameters
    ----------
    q : ndarray, shape (K, 4), unit and sign-continuous (as ``prepare_keys`` gives)
    turns : ndarray, shape (K−1, 3), or None

    Returns
    -------
    q : ndarray, shape (K, 4), ``q[i+1] · (q[i] exp(L[i])) > 0`` on long segments
    L : ndarray, shape (K−1, 3), half-angle logs (the short ones where not long), or None
        where no segment is long
    long : ndarray of bool, shape (K−1,), segments that follow a turn past ``π``
    """
    long = np.zeros(max(len(q) - 1, 0), bool)
    if turns is None or len(long) == 0 or not (long := np.linalg.norm(turns, axis=-1) > LONG_TURN).any():
        return q, None, long
    L = _short_logs(q[:-1], q[1:])
    out, short = q.copy(), L.copy()
    sign = 1.0                                   # out[i] = sign · q[i]
    for i in np.flatnonzero(long):
        out[i + 1:] = sign * q[i + 1:]
        L[i] = nearest_log(hamilton(out[i] * _CONJ, out[i + 1]), 0.5 * turns[i], np.pi)
        if hamilton(out[i], _exp(L[i])) @ out[i + 1] < 0:
            sign = -sign
            out[i + 1:] = sign * q[i + 1:]
        long[i] = not np.allclose(L[i], short[i], rtol=0.0, atol=1e-12)
    return out, L, long


def _exp(v):
    """``exp([0, v])`` for half-angle vectors ``v`` (…, 3)."""
    vn = np.linalg.norm(v, axis=-1)
    s = np.where(vn > 0, np.sin(vn) / np.where(vn > 0, vn, 1.0), 1.0)
    return np.concatenate([np.cos(vn)[..., None], v * s[..., None]], axis=-1)


def wound_track(base, L):
    """The great-circle track ``base exp(u L)`` as ``(perp (S, 4), theta (S,))``:
    ``cos(uθ) base + sin(uθ) perp`` with ``perp = base · [0, L/‖L‖]``, ``θ = ‖L‖``."""
    theta = np.linalg.norm(L, axis=-1)
    axis = np.zeros(L.shape[:-1] + (4,))
    axis[..., 1:] = L / np.where(theta > 0, theta, 1.0)[..., None]
    axis[..., 1] = np.where(theta > 0, axis[..., 1], 1.0)
    return hamilton(base, axis), theta


def control_logs(a, b, q0, L, ref):
    """SQUAD's wound control-track logs, (S, 3): the log ``M`` of ``a⁻¹ b`` (exactly, that
    quaternion) whose track ``a exp(uM)`` stays nearest the key track ``q0 exp(uL)``.

    Candidates are the log nearest to ``ref`` (``L − X + Y`` with ``a = q0 exp(X)``,
    ``b = q1 exp(Y)``) and its neighbours a revolution either way along its axis; the one
    whose largest angle (on the unit sphere) from the key track at ``u = ¼, ½, ¾`` is least
    wins, so that SQUAD's outer slerp between the two tracks never nears half a revolution.
    """
    r = hamilton(a * _CONJ, b)
    M = nearest_log(r, ref, 2.0 * np.pi)
    n = np.linalg.norm(M, axis=-1, keepdims=True)
    nl = np.linalg.norm(L, axis=-1, keepdims=True)
    axis = np.where(n > 0, M / np.where(n > 0, n, 1.0), L / np.where(nl > 0, nl, 1.0))   # M = 0: the key track's
    best, worst = M, np.full(len(M), np.inf)
    for k in (0.0, -1.0, 1.0):
        cand = M + axis * (2.0 * np.pi * k)
        far = np.zeros(len(M))
        for u in (0.25, 0.5, 0.75):
            A = hamilton(q0, _exp(u * L))
            B = hamilton(a, _exp(u * cand))
            far = np.maximum(far, np.arccos(np.clip(np.sum(A * B, axis=-1), -1.0, 1.0)))
        better = far < worst - 1e-12
        best = np.where(better[:, None], cand, best)
        worst = np.where(better, far, worst)
    return best


def long_turn_detours(curve, t, keys, key_times, turns):
    """The segments that follow a turn past half a turn where the sampled curve travels more than
    :data:`DETOUR` more or less than that turn (SQUAD's tangents can swing such a segment a
    revolution off; SLERP travels it exactly).

    Parameters
    ----------
    curve : ndarray, shape (n, 4), the curve at the sorted times ``t`` (n,) (a bake's check
        times); a segment whose samples are a quarter turn or more apart, or too few to follow
        its turn a quarter turn a step, is not measured
    keys : ndarray, shape (K, 4), unit and sign-continuous, at ``key_times`` (K,)
    turns : ndarray, shape (K−1, 3), or None

    Returns
    -------
    list of (i, travelled, turned): segment ``i`` (from key ``i``), radians, those said only
    """
    _, L, long = wind_keys(keys, turns)
    return segment_detours(curve, t, key_times, L, long)


def segment_detours(curve, t, key_times, L, long):
    """:func:`long_turn_detours` of keys already wound: their logs ``L`` (K−1, 3) or None and
    the ``long`` (K−1,) mask :func:`wind_keys` gave."""
    if L is None:
        return []
    out = []
    for i in np.flatnonzero(long):
        turned = 2.0 * float(np.linalg.norm(L[i]))
        a, b = np.searchsorted(t, key_times[i], side="left"), np.searchsorted(t, key_times[i + 1], side="right")
        r = hamilton(curve[a:b - 1] * _CONJ, curve[a + 1:b])               # each step's relative rotation
        steps = 2.0 * np.arctan2(np.linalg.norm(r[:, 1:], axis=-1), np.abs(r[:, 0]))
        if len(steps) * _RESOLVED <= turned or steps.max() >= _RESOLVED:   # too few samples to follow it
            continue
        travelled = float(steps.sum())
        if abs(travelled - turned) > DETOUR:
            out.append((int(i), travelled, turned))
    return out
