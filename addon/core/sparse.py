"""Error-bounded key reduction for baked curves (numpy only).

Blender interpolates a quaternion F-curve channel by channel and normalizes the
result when it builds the matrix (normalized linear interpolation, NLERP; notes
section 3), from keys stored as float32. Given a densely sampled exact curve, these
functions choose the fewest samples to key such that what Blender evaluates from
those keys stays within a tolerance of the exact curve at every sample.

Greedy reach: from each kept key, the next kept key is the last sample before the
first span (in Blender's sense) that leaves the tolerance. All candidate spans of a
window are checked in one vectorized call, so the Python loop runs about once per
written key, not per frame.
"""

import numpy as np

__all__ = ["reduce_keys", "rotation_span_errors", "location_span_errors"]


def _f32(a):
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def _window(t, a, b_max):
    """Local parameters u[j, k] of sample a+k on the span a → a+1+j, with a validity mask."""
    w = b_max - a
    dt = t[a:b_max + 1] - t[a]                        # (w + 1,)
    u = dt[None, :] / dt[1:, None]                   # (w, w + 1)
    valid = np.arange(w + 1)[None, :] <= np.arange(1, w + 1)[:, None]
    return u, valid


def rotation_span_errors(t, q):
    """Batch span check for quaternion samples ``q`` (n, 4), sign-continuous.

    Returns ``errors(a, b_max)``: for every end ``b`` in ``a+1..b_max``, the largest
    angle (degrees) between the exact samples ``a..b`` and what Blender evaluates from
    float32 keys at ``a`` and ``b`` only (per-channel linear, then normalized).
    """
    q32 = _f32(q)

    def errors(a, b_max):
        u, valid = _window(t, a, b_max)
        ends = q32[a + 1:b_max + 1]                                      # (w, 4)
        lin = q32[a] + u[..., None] * (ends - q32[a])[:, None, :]         # (w, w+1, 4)
        d = np.abs(np.einsum("jkc,kc->jk", lin, q[a:b_max + 1])) / np.linalg.norm(lin, axis=-1)
        d = np.where(valid, d, 1.0).min(axis=1)
        return np.degrees(2.0 * np.arccos(np.minimum(d, 1.0)))
    return errors


def location_span_errors(t, p):
    """Batch span check for positions ``p`` (n, 3) under linear interpolation: distance."""
    p32 = _f32(p)

    def errors(a, b_max):
        u, valid = _window(t, a, b_max)
        ends = p32[a + 1:b_max + 1]
        lin = p32[a] + u[..., None] * (ends - p32[a])[:, None, :]
        e = np.linalg.norm(lin - p[a:b_max + 1][None], axis=-1)
        return np.where(valid, e, 0.0).max(axis=1)
    return errors


def reduce_keys(n, span_errors, tolerance, must_keep=(), window=8, max_window=512):
    """Indices of the samples to key, first and last always included.

    From each kept key ``a`` the next one is the last ``b`` such that every span
    ``a → a+1 … a → b`` stays within ``tolerance``; candidates are checked a window at a
    time in one vectorized call, the window doubling while all of it fits, up to
    ``max_window`` samples (memory grows with its square: 512 needs about 8 MB), so a
    long hold gets a key every ``max_window`` samples.

    Parameters
    ----------
    n : int, number of samples
    span_errors : callable ``(a, b_max) -> ndarray (b_max − a,)``, the largest error over
        samples ``a..b`` for each end ``b`` when only ``a`` and ``b`` are keyed
    tolerance : float; 0 keeps every sample
    must_keep : iterable of int, indices kept regardless (spans never cross them)

    Returns
    -------
    ndarray of int, sorted
    """
    if tolerance < 0:
        raise ValueError(f"tolerance must be >= 0, got {tolerance:g}")
    if n <= 2 or tolerance == 0:
        return np.arange(n)
    stops = sorted({0, n - 1, *(int(i) for i in must_keep if 0 <= i < n)})
    keep = [0]
    for hi in stops[1:]:
        a = keep[-1]
        w = window
        while a < hi:
            b_max = min(hi, a + w)
            err = span_errors(a, b_max)
            over = np.flatnonzero(err > tolerance)
            if len(over) == 0 and b_max < hi and w < max_window:
                w = min(2 * w, max_window)               # all of it fits: look farther
                continue
            b = a + (int(over[0]) if len(over) else len(err))   # last end before the first miss
            b = max(b, a + 1)                            # a neighbour is always exact
            keep.append(b)
            a = b
            w = min(max_window, max(window, 2 * (b - keep[-2])))
    return np.array(keep)
