"""Error-bounded key reduction for baked curves (numpy only).

Blender interpolates a quaternion F-curve channel by channel and normalizes the
result when it builds the matrix (normalized linear interpolation, NLERP; notes
section 3), from keys stored as float32. Given a densely sampled exact curve, these
functions choose the fewest samples to key such that what Blender evaluates from
those keys stays within a tolerance of the exact curve at every sample.

Greedy furthest reach: from each kept key, the next kept key is the farthest sample
whose straight segment (in Blender's sense) stays within the tolerance over every
sample in between, found by doubling then bisection. Each test is one vectorized
check over the span; the Python loop runs once per written key, not per frame.
"""

import numpy as np

__all__ = ["reduce_keys", "rotation_span_error", "location_span_error", "nlerp_error_deg"]


def _f32(a):
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def nlerp_error_deg(t, q, a, b, q32=None):
    """Largest angle (degrees) between the exact ``q[a:b+1]`` and NLERP of float32 keys a, b."""
    q32 = _f32(q) if q32 is None else q32
    u = ((t[a:b + 1] - t[a]) / (t[b] - t[a]))[:, None]
    lin = q32[a] + u * (q32[b] - q32[a])
    lin /= np.linalg.norm(lin, axis=1, keepdims=True)
    d = np.abs(np.einsum("ij,ij->i", lin, q[a:b + 1]))
    return float(np.degrees(2.0 * np.arccos(np.minimum(d.min(), 1.0))))


def rotation_span_error(t, q):
    """Span check for quaternion samples ``q`` (n, 4), sign-continuous: degrees."""
    q32 = _f32(q)
    return lambda a, b: nlerp_error_deg(t, q, a, b, q32)


def location_span_error(t, p):
    """Span check for positions ``p`` (n, 3) under linear interpolation: distance."""
    p32 = _f32(p)

    def err(a, b):
        u = ((t[a:b + 1] - t[a]) / (t[b] - t[a]))[:, None]
        lin = p32[a] + u * (p32[b] - p32[a])
        return float(np.sqrt(((lin - p[a:b + 1]) ** 2).sum(axis=1).max()))
    return err


def reduce_keys(n, span_error, tolerance, must_keep=()):
    """Indices of the samples to key, first and last always included.

    Parameters
    ----------
    n : int, number of samples
    span_error : callable ``(a, b) -> float``, largest error over samples ``a..b`` when
        only ``a`` and ``b`` are keyed
    tolerance : float; 0 keeps every sample
    must_keep : iterable of int, indices that are kept regardless (spans never cross them)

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
    for lo, hi in zip(stops[:-1], stops[1:]):
        a = lo
        while a < hi:
            step, good = 1, a + 1                    # a neighbour is always exact
            while True:                              # doubling
                b = min(hi, a + 2 * step)
                if b == good or span_error(a, b) > tolerance:
                    bad = b if b != good else None
                    break
                good, step = b, 2 * step
                if b == hi:
                    bad = None
                    break
            if bad is not None:                      # bisection between good and bad
                while bad - good > 1:
                    mid = (good + bad) // 2
                    if span_error(a, mid) <= tolerance:
                        good = mid
                    else:
                        bad = mid
            keep.append(good)
            a = good
    return np.array(keep)
