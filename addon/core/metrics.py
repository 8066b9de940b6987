"""Measured figures of sampled orientations (numpy only).

Everything here takes orientations that something else evaluated (Blender's
F-curves, in the comparison) and measures them; nothing re-interpolates.
"""

import numpy as np

from ._checks import as_unit_quaternions, as_times
from .algebra import hamilton
from .euler import to_euler

__all__ = ["angular_velocity", "speed_figures", "flight_metrics", "gimbal_frames", "verdict"]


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
    return _velocity(q, t)


def _angles_deg(a, b):
    """Rotation angles (degrees) between validated unit quaternions, q ≡ −q."""
    d = np.abs(np.einsum("...i,...i->...", a, b))
    return np.degrees(2.0 * np.arccos(np.minimum(d, 1.0)))


def _velocity(q, t):
    """:func:`angular_velocity` for validated unit ``q`` (n, 4) and times (n,)."""
    dt = np.diff(t)
    r = hamilton(q[1:], q[:-1] * [1.0, -1.0, -1.0, -1.0])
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


def gimbal_frames(qs, times, order, margin_deg=5.0, euler=None):
    """Times where the Euler middle angle of ``order`` is within ``margin_deg`` of ±90°.

    ``euler`` (n, 3) radians may give the Euler values directly (an Euler twin's own
    channels); otherwise they are converted from ``qs``.
    """
    e = to_euler(qs, order) if euler is None else np.asarray(euler, dtype=np.float64)
    middle = "XYZ".index(order[1])
    off = np.abs(90.0 - np.abs(np.degrees(np.mod(e[:, middle] + np.pi, 2 * np.pi) - np.pi)))
    return np.asarray(times)[off <= margin_deg]


def flight_metrics(qs, times, key_frames, reference=None, order="XYZ", margin_deg=5.0,
                   euler=None, raw_norms=None):
    """All comparison figures of one sampled orientation track.

    Parameters
    ----------
    qs : (n, 4) evaluated orientations at ``times`` (n,), strictly increasing
    key_frames : (K,) key pose frames
    reference : (n, 4), optional, the SQUAD twin at the same times (for deviation)
    order : Euler order for gimbal-lock proximity
    euler : (n, 3), optional, the Euler channel values (for an Euler twin)
    raw_norms : (n,), optional, |q| before normalization (native quaternion curves)

    Returns
    -------
    dict of floats and lists; units are in the names (``_deg``, ``_per_frame``).
    """
    t = as_times(times)
    q = as_unit_quaternions(qs, "qs")
    if q.ndim != 2 or t.shape != (len(q),) or (np.diff(t) <= 0).any():
        raise ValueError(f"qs (n, 4) and strictly increasing times (n,) must match, got {q.shape}, {t.shape}")
    w = np.degrees(_velocity(q, t))                             # °/frame, (n-1, 3)
    speed = np.linalg.norm(w, axis=1)
    mid = 0.5 * (t[1:] + t[:-1])
    acc = np.diff(w, axis=0) / np.diff(mid)[:, None]            # °/frame², (n-2, 3)
    kf = np.asarray(key_frames, dtype=np.float64)
    jumps = []
    for f in kf[1:-1]:
        k = int(np.searchsorted(t, f))
        if 0 < k < len(t) - 1 and abs(t[k] - f) < 1e-6:
            jumps.append(float(np.linalg.norm(w[k] - w[k - 1])))
    key_q = q[np.clip(np.searchsorted(t, kf), 0, len(t) - 1)]
    geodesic = float(_angles_deg(key_q[:-1], key_q[1:]).sum()) if len(kf) > 1 else 0.0
    travelled = float(_angles_deg(q[:-1], q[1:]).sum())
    k_peak = int(np.argmax(speed))
    out = {
        "peak_speed_deg_per_frame": float(speed[k_peak]),
        "peak_speed_frame": float(t[k_peak]),
        "mean_speed_deg_per_frame": float(speed.mean()),
        "rms_acceleration_deg_per_frame2": float(np.sqrt((np.linalg.norm(acc, axis=1) ** 2).mean()))
        if len(acc) else 0.0,
        "key_velocity_jumps_deg_per_frame": jumps,
        "max_key_velocity_jump_deg_per_frame": max(jumps) if jumps else 0.0,
        "travelled_deg": travelled,
        "geodesic_key_to_key_deg": geodesic,
        "travel_ratio": travelled / geodesic if geodesic > 0 else 1.0,
    }
    g = gimbal_frames(q, t, order, margin_deg, euler)
    out["gimbal_frames"] = sorted({float(np.round(f)) for f in g})
    out["gimbal_frame_count"] = len(out["gimbal_frames"])
    if reference is not None:
        dev = _angles_deg(q, as_unit_quaternions(reference, "reference"))
        out["max_deviation_from_squad_deg"] = float(dev.max())
        out["mean_deviation_from_squad_deg"] = float(dev.mean())
    if euler is not None:
        de = np.degrees(np.abs(np.diff(np.asarray(euler, dtype=np.float64), axis=0))).max(axis=1)
        out["max_euler_channel_step_deg"] = float(de.max()) if len(de) else 0.0
    if raw_norms is not None:
        out["min_quaternion_norm"] = float(np.min(raw_norms))
    return out


def verdict(label, m, euler=False):
    """One plain-language sentence about a twin's metrics (gimbal lock only matters,
    and is only mentioned, for a twin that interpolates Euler angles: ``euler``)."""
    parts = []
    if euler and m.get("gimbal_frame_count"):
        n = m["gimbal_frame_count"]
        parts.append(f"{n} frame{'s' if n != 1 else ''} near gimbal lock")
    parts.append(f"peak speed {m['peak_speed_deg_per_frame']:.1f}°/frame at frame {m['peak_speed_frame']:g}")
    if m.get("max_key_velocity_jump_deg_per_frame", 0) > 0.05:
        parts.append(f"speed jumps by up to {m['max_key_velocity_jump_deg_per_frame']:.1f}°/frame at keys")
    if m.get("travel_ratio", 1.0) > 1.05:
        parts.append(f"turns {100 * (m['travel_ratio'] - 1):.0f}% farther than needed")
    if m.get("min_quaternion_norm", 1.0) < 0.99:
        parts.append(f"|q| shrinks to {m['min_quaternion_norm']:.2f} between keys")
    if "max_deviation_from_squad_deg" in m and m["max_deviation_from_squad_deg"] > 0.01:
        parts.append(f"up to {m['max_deviation_from_squad_deg']:.1f}° off the SQUAD path")
    return f"{label}: " + ", ".join(parts)
