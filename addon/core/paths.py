"""Location paths through key positions, on the keys' timing (numpy only)."""

import numpy as np

from ._checks import as_times, as_key_times

__all__ = ["LOCATION_INTERPOLATIONS", "interpolate_locations", "key_velocities"]

LOCATION_INTERPOLATIONS = ("LINEAR", "SMOOTH")


def _as_points(points):
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"locations must have shape (K, 3), got shape {p.shape}")
    bad = ~np.isfinite(p).all(axis=1)
    if bad.any():
        raise ValueError(f"locations[{int(np.argmax(bad))}] is not finite")
    return p


def interpolate_locations(points, key_times, times, mode="LINEAR"):
    """Positions at ``times`` on a path through ``points`` reached at ``key_times``.

    ``'LINEAR'``: straight segments at constant speed. ``'SMOOTH'``: a C1 cubic
    Hermite spline in time (Catmull-Rom with uneven timing): the velocity at key ``i``
    is ``(P_{i+1} − P_{i−1}) / (t_{i+1} − t_{i−1})``, the chord over both intervals as
    for SQUAD's angular velocity, limited to twice the neighbouring chord speeds so
    that short intervals next to long ones do not overshoot; at the end keys it is
    the chord speed. Times outside the key range hold the end positions.

    Parameters
    ----------
    points : array_like, shape (K, 3)
    key_times : array_like, shape (K,), strictly increasing
    times : array_like, shape (n,)
    mode : {'LINEAR', 'SMOOTH'}

    Returns
    -------
    ndarray, shape (n, 3)
    """
    if mode not in LOCATION_INTERPOLATIONS:
        raise ValueError(f"unknown location interpolation {mode!r}: use one of "
                         f"{', '.join(LOCATION_INTERPOLATIONS)}")
    p = _as_points(points)
    kt = as_key_times(key_times, len(p))
    t = as_times(times, "times")
    if len(p) == 0:
        raise ValueError("locations needs at least 1 point, got 0")
    if len(p) == 1:
        return np.repeat(p, t.size, axis=0).reshape(t.shape + (3,))
    tc = np.clip(t, kt[0], kt[-1])
    seg = np.clip(np.searchsorted(kt, tc, side="right") - 1, 0, len(kt) - 2)
    h = np.diff(kt)
    u = ((tc - kt[seg]) / h[seg])[..., None]
    p0, p1 = p[seg], p[seg + 1]
    if mode == "LINEAR":
        return p0 + u * (p1 - p0)
    vel = key_velocities(p, kt)
    m0, m1 = vel[seg] * h[seg, None], vel[seg + 1] * h[seg, None]
    u2, u3 = u * u, u * u * u
    return ((2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0
            + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1)


def key_velocities(points, key_times):
    """Velocities (K, 3), per frame, of the SMOOTH path at its keys.

    ``(P_{i+1} − P_{i−1}) / (t_{i+1} − t_{i−1})`` inside, limited to twice the slower
    neighbouring chord speed; the chord speed at the end keys. With these, segment
    ``i`` is the cubic Hermite curve, which is also the Bezier curve with handles a third
    of the interval away along the velocity: that is how the bake writes it.
    """
    p = np.asarray(points, dtype=np.float64)
    kt = np.asarray(key_times, dtype=np.float64)
    h = np.diff(kt)
    chord = np.diff(p, axis=0)
    vel = np.empty_like(p)
    vel[0], vel[-1] = chord[0] / h[0], chord[-1] / h[-1]
    if len(p) > 2:
        v = (p[2:] - p[:-2]) / (kt[2:] - kt[:-2])[:, None]
        cap = 2.0 * np.minimum(np.linalg.norm(chord[:-1], axis=1) / h[:-1],
                               np.linalg.norm(chord[1:], axis=1) / h[1:])
        vn = np.linalg.norm(v, axis=1)
        vel[1:-1] = np.where((vn > cap)[:, None], v * (cap / np.where(vn > 0, vn, 1.0))[:, None], v)
    return vel
