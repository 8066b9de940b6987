"""Measured figures of sampled orientations (numpy only).

Everything here takes orientations that something else evaluated (Blender's
depsgraph, in the comparison) and measures them; nothing re-interpolates. The
sentences built from these figures live in :mod:`.verdicts`.
"""

import numpy as np

from ._checks import as_unit_quaternions, as_times
from .algebra import hamilton
from .euler import to_euler
from .rotation import angle_between

__all__ = ["angular_velocity", "speed_figures", "peak_index", "PEAK_PLATEAU", "flight_metrics", "gimbal_frames",
           "KEY_PROBE_OFFSETS", "key_probe_times", "key_velocity_jumps"]

# Offsets (frames) of the one-sided samples either side of a key that the velocity
# limits are fitted to: 8 samples within 1/8 frame, short enough to stay inside the
# first piece of any bake keyed at up to 8 samples per frame.
KEY_PROBE_OFFSETS = np.arange(1, 9) / 64.0
_CONJ = np.array([1.0, -1.0, -1.0, -1.0])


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
    q, t = _track(qs, times)
    return _rotvec(hamilton(q[1:], q[:-1] * _CONJ)) / np.diff(t)[:, None]


def _track(qs, times):
    q = as_unit_quaternions(qs, "qs")
    t = as_times(times)
    if q.ndim != 2 or t.shape != (len(q),):
        raise ValueError(f"qs (n, 4) and times (n,) must match, got {q.shape} and {t.shape}")
    dt = np.diff(t)
    if (dt <= 0).any():
        raise ValueError(f"times must be strictly increasing: times[{int(np.argmax(dt <= 0)) + 1}]")
    return q, t


def _rotvec(r):
    """Rotation vectors (axis × angle, radians) of unit quaternions ``r`` (..., 4), q ≡ −q."""
    r = np.where(r[..., :1] < 0, -r, r)
    vn = np.linalg.norm(r[..., 1:], axis=-1)
    ang = 2.0 * np.arctan2(vn, r[..., 0])
    return r[..., 1:] * np.where(vn > 0, ang / np.where(vn > 0, vn, 1.0), 2.0)[..., None]


def _deg_between(a, b):
    return np.degrees(angle_between(a, b))


# Speeds within this fraction of the peak are the peak's plateau (SLERP turns at one rate for a
# whole segment): its first interval is the peak's, whoever sampled it (float32 curves or float64).
PEAK_PLATEAU = 1e-4


def peak_index(speed):
    """Index of the peak of ``speed`` (n,): the first interval within :data:`PEAK_PLATEAU` of the maximum."""
    speed = np.asarray(speed, dtype=np.float64)
    return int(np.argmax(speed >= speed.max() * (1.0 - PEAK_PLATEAU)))


def speed_figures(qs, times):
    """Angular-speed summary of a sampled flight, in degrees per frame.

    Returns
    -------
    dict with ``peak`` and ``mean`` speed (°/frame), ``peak_frame`` (the time where the
    peak interval starts: the first within :data:`PEAK_PLATEAU` of the peak), ``speed_cv``
    (standard deviation over mean: 0 is perfectly
    even) and ``max_jump``, the largest change of angular velocity between consecutive
    intervals (°/frame): where it spikes, the motion jerks. (It is not the jump at a
    key, which is :func:`key_velocity_jumps`.)
    """
    t = as_times(times)
    w = angular_velocity(qs, t)
    speed = np.degrees(np.linalg.norm(w, axis=1))
    jumps = np.degrees(np.linalg.norm(np.diff(w, axis=0), axis=1))
    k = peak_index(speed)
    mean = float(speed.mean())
    return {"peak": float(speed[k]), "peak_frame": float(t[k]), "mean": mean,
            "speed_cv": float(speed.std() / mean) if mean > 0 else 0.0,
            "max_jump": float(jumps.max()) if len(jumps) else 0.0}


def key_probe_times(key_frames, offsets=KEY_PROBE_OFFSETS):
    """Times of the one-sided samples around every interior key.

    Returns
    -------
    ndarray, shape (K − 2, 2, m): ``[:, 0]`` before the key, ``[:, 1]`` after it
    """
    kf = np.asarray(key_frames, dtype=np.float64)[1:-1]
    return kf[:, None, None] + np.array([-1.0, 1.0])[:, None] * np.asarray(offsets)[None, None, :]


def key_velocity_jumps(key_q, probe_q, offsets=KEY_PROBE_OFFSETS):
    """Jump of the world angular velocity at each key, from both one-sided limits.

    Each side's velocity at the key is the slope at 0 of a cubic (through the key)
    fitted to the rotation vectors ``2 log(q(t_k ± s) q(t_k)⁻¹)`` at the offsets ``s``:
    a one-sided derivative, free of the acceleration term that a plain difference
    over a finite step carries. A curve that is smooth at the key gives ≈ 0.

    Parameters
    ----------
    key_q : array_like, shape (J, 4), orientations at the keys
    probe_q : array_like, shape (J, 2, m, 4), at :func:`key_probe_times` (same offsets)
    offsets : array_like, shape (m,), m ≥ 3

    Returns
    -------
    jumps : ndarray, shape (J,), °/frame
    before, after : ndarray, shape (J, 3), one-sided angular velocities, °/frame
    """
    s = np.asarray(offsets, dtype=np.float64)
    kq = as_unit_quaternions(key_q, "key_q")
    pq = as_unit_quaternions(probe_q, "probe_q")
    if s.ndim != 1 or len(s) < 3 or (s <= 0).any():
        raise ValueError(f"offsets must be 3 or more positive steps, got {s.tolist()}")
    if kq.ndim != 2 or pq.shape != (len(kq), 2, len(s), 4):
        raise ValueError(f"key_q (J, 4) and probe_q (J, 2, {len(s)}, 4) must match, got {kq.shape} and {pq.shape}")
    r = _rotvec(hamilton(pq, (kq * _CONJ)[:, None, None, :]))          # (J, 2, m, 3)
    slope = [np.linalg.pinv(np.stack([(sign * s) ** p for p in (1, 2, 3)], axis=1))[0] for sign in (-1, 1)]
    before = np.degrees(np.einsum("m,jmc->jc", slope[0], r[:, 0]))
    after = np.degrees(np.einsum("m,jmc->jc", slope[1], r[:, 1]))
    return np.linalg.norm(after - before, axis=1), before, after


def gimbal_frames(qs, times, order, margin_deg=5.0, euler=None):
    """Times where the Euler middle angle of ``order`` is within ``margin_deg`` of ±90°.

    ``euler`` (n, 3) radians may give the Euler values directly (an Euler twin's own
    channels); otherwise they are converted from ``qs``.
    """
    e = to_euler(qs, order) if euler is None else np.asarray(euler, dtype=np.float64)
    middle = "XYZ".index(order[1])
    off = np.abs(90.0 - np.abs(np.degrees(np.mod(e[:, middle] + np.pi, 2 * np.pi) - np.pi)))
    return np.asarray(times)[off <= margin_deg]


def _key_indices(t, kf):
    i = np.clip(np.searchsorted(t, kf), 0, len(t) - 1)
    j = np.clip(i - 1, 0, len(t) - 1)
    i = np.where(np.abs(t[j] - kf) < np.abs(t[i] - kf), j, i)
    off = np.abs(t[i] - kf)
    if (off > 1e-6).any():
        k = int(np.argmax(off > 1e-6))
        raise ValueError(f"key frame {kf[k]:g} is not among the sample times: sample on core.sample_grid")
    return i


def travel_figures(key_qs, travelled, key_turns_deg=None):
    """The turn needed from key pose to key pose and the travel against it.

    ``key_qs`` (K, 4) the orientations at the key frames, ``travelled`` the degrees turned
    in all, ``key_turns_deg`` (K − 1,) optional, how far the user's animation turns on each
    segment: past 180° it is the turn needed there instead of the geodesic.

    Returns ``{"geodesic_key_to_key_deg", "user_turn_deg", "travel_ratio"}``.
    """
    chords = _deg_between(key_qs[:-1], key_qs[1:])
    needed = chords
    if key_turns_deg is not None:
        turn = np.asarray(key_turns_deg, dtype=np.float64)
        needed = np.where(turn > 180.0, turn, chords)
    user_turn = float(needed.sum())
    return {"geodesic_key_to_key_deg": float(chords.sum()), "user_turn_deg": user_turn,
            "travel_ratio": travelled / user_turn if user_turn > 1e-6 else 1.0}


def flight_metrics(qs, times, key_frames, reference=None, order="XYZ", margin_deg=5.0,
                   euler=None, raw_norms=None, key_probes=None, key_turns_deg=None, gimbal_euler=None):
    """All comparison figures of one sampled orientation track.

    Parameters
    ----------
    qs : (n, 4) evaluated orientations at ``times`` (n,), strictly increasing, every
        key frame among them (``core.sample_grid``)
    key_frames : (K,) key pose frames
    reference : (n, 4), optional, the SQUAD twin at the same times (for deviation)
    order : Euler order for gimbal-lock proximity
    euler : (n, 3), optional, the Euler channel values (for an Euler twin)
    gimbal_euler : (n, 3), optional, the Euler values gimbal-lock proximity is counted on
        (default: ``euler``, else ``qs`` converted)
    raw_norms : (n,), optional, |q| before normalization (native quaternion curves)
    key_probes : (K − 2, 2, m, 4), the orientations at :func:`key_probe_times`;
        needed when there are interior keys (the velocity jumps at keys)
    key_turns_deg : (K − 1,), optional, how far the user's animation turns on each segment
        (degrees); where past 180° it is the turn needed there instead of the geodesic
        (``user_turn_deg``, and ``travel_ratio`` is the travel against it)

    Returns
    -------
    dict of floats and lists; units are in the names (``_deg``, ``_per_frame``).
    """
    q, t = _track(qs, times)
    kf = np.asarray(key_frames, dtype=np.float64)
    ki = _key_indices(t, kf)
    w = np.degrees(_rotvec(hamilton(q[1:], q[:-1] * _CONJ)) / np.diff(t)[:, None])   # °/frame, (n-1, 3)
    speed = np.linalg.norm(w, axis=1)
    mid = 0.5 * (t[1:] + t[:-1])
    acc = np.diff(w, axis=0) / np.diff(mid)[:, None]                                  # °/frame², (n-2, 3)
    if len(kf) > 2:
        if key_probes is None:
            raise ValueError("key_probes is needed for the velocity jumps at the interior keys")
        jumps = key_velocity_jumps(q[ki[1:-1]], key_probes)[0].tolist()
    else:
        jumps = []
    geodesic = float(_deg_between(q[ki[:-1]], q[ki[1:]]).sum())
    travelled = float(_deg_between(q[:-1], q[1:]).sum())
    k_peak = peak_index(speed)
    out = {
        "peak_speed_deg_per_frame": float(speed[k_peak]),
        "peak_speed_frame": float(t[k_peak]),
        "mean_speed_deg_per_frame": float(speed.mean()),
        "rms_acceleration_deg_per_frame2": float(np.sqrt((acc ** 2).sum(axis=1).mean())) if len(acc) else 0.0,
        "key_velocity_jump_frames": kf[1:-1].tolist(),
        "key_velocity_jumps_deg_per_frame": jumps,
        "max_key_velocity_jump_deg_per_frame": max(jumps) if jumps else 0.0,
        "travelled_deg": travelled,
        "geodesic_key_to_key_deg": geodesic,
        **travel_figures(q[ki], travelled, key_turns_deg),         # the turn needed, and travel against it
    }
    g = gimbal_frames(q, t, order, margin_deg, euler if gimbal_euler is None else gimbal_euler)
    out["gimbal_frames"] = sorted({float(np.round(f)) for f in g})
    out["gimbal_frame_count"] = len(out["gimbal_frames"])
    if reference is not None:
        dev = _deg_between(q, as_unit_quaternions(reference, "reference"))
        out["max_deviation_from_squad_deg"] = float(dev.max())
        out["mean_deviation_from_squad_deg"] = float(dev.mean())
    if euler is not None:
        de = np.degrees(np.abs(np.diff(np.asarray(euler, dtype=np.float64), axis=0)))
        out["max_euler_channel_step_deg"] = float(de.max()) if len(de) else 0.0
    if raw_norms is not None:
        out["min_quaternion_norm"] = float(np.min(raw_norms))
    return out
