"""The sample grid: the one place that decides at which times a flight is sampled.

Bake, comparison, metrics and checks all sample on this grid, so that every key time
is among the samples (fractional key frames included) and every whole frame and
subframe step inside the key range is too.
"""

import numpy as np

from ._checks import as_key_times

__all__ = ["sample_grid", "sorted_union", "MERGE_EPS"]

# Grid steps closer than this (frames) to a key time are replaced by the key time.
MERGE_EPS = 1e-6


def _checked(key_times, per_frame):
    kt = np.atleast_1d(np.asarray(key_times, dtype=np.float64))
    kt = as_key_times(kt, len(kt))
    if len(kt) == 0:
        raise ValueError("key_times is empty: give at least one key time")
    if isinstance(per_frame, bool) or int(per_frame) != per_frame or per_frame < 1:
        raise ValueError(f"per_frame must be a whole number of samples per frame, at least 1, got {per_frame!r}")
    return kt, int(per_frame)


def sample_grid(key_times, per_frame=1):
    """Sorted sample times from the first to the last key time.

    The union of the steps ``k / per_frame`` (whole frames and their subframes) that
    lie within ``[key_times[0], key_times[-1]]`` and the key times themselves; a step
    within :data:`MERGE_EPS` of a key time gives way to the key time.

    Parameters
    ----------
    key_times : array_like, shape (K,), finite, strictly increasing, in frames
    per_frame : int, samples per frame, at least 1

    Returns
    -------
    ndarray, shape (n,), strictly increasing; ``key_times`` is a subset of it
    """
    kt, m = _checked(key_times, per_frame)
    lo, hi = np.ceil(kt[0] * m - MERGE_EPS), np.floor(kt[-1] * m + MERGE_EPS)
    steps = np.arange(lo, hi + 1) / m
    return sorted_union(steps[~_near_keys(steps, kt, int(lo), m)], kt)


def sorted_union(a, b):
    """``np.union1d`` of two sorted 1-D arrays in linear time (a stable sort merges two runs).

    Returns
    -------
    ndarray, shape (n,), sorted, each value once
    """
    both = np.sort(np.concatenate([np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)]),
                   kind="stable")
    return both[np.concatenate([[True], both[1:] != both[:-1]])] if len(both) else both


def _near_keys(steps, kt, lo, m):
    """Mask of ``steps`` (``k / m`` for k = lo, lo + 1, …) within MERGE_EPS of a key time: for
    each key only the step nearest to it can be (steps are 1/m > 2·MERGE_EPS apart), O(n + K)."""
    if m > 0.25 / MERGE_EPS:                   # steps too close for that: every key time searched
        i = np.searchsorted(kt, steps)
        after = np.abs(steps - kt[np.minimum(i, len(kt) - 1)])
        before = np.abs(steps - kt[np.maximum(i - 1, 0)])
        return np.minimum(after, before) <= MERGE_EPS
    near = np.zeros(len(steps), dtype=bool)
    i = np.rint(kt * m).astype(np.int64) - lo
    inside = (i >= 0) & (i < len(steps))
    i, k = i[inside], kt[inside]
    near[i[np.abs(steps[i] - k) <= MERGE_EPS]] = True
    return near
