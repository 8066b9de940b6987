"""Sparse Bezier keys for a quaternion curve: the fewest key frames within a tolerance.

All four channels share the key frames. A segment between kept samples ``a`` and
``b`` is the Bezier of :mod:`addon.core.hermite` with the exact one-sided slopes at
its ends; it depends on nothing else, so whether it stays within the tolerance at
every check time between them (the fine grid, 8 or more per frame) is a property
of the pair alone. The choice runs in two passes:

1. greedy reach with handles a third of the interval (``λ = 1``): from each kept
   key, the farthest sample that still fits, found by doubling then bisecting the
   span (each probe checks every check time inside it, so a kept span always fits,
   whether or not fitting is monotone in the span);
2. merging with fitted handle lengths: for each chosen key that is not a must-keep
   pose, the span over it is tried with the handle lengths ``(λᴿ_a, λᴸ_b)`` that give
   the smallest largest error on a grid around 1 (ranked at every fourth check time,
   the best three checked at all; lengths keep the slopes, so the curve stays C1),
   and the key is dropped where that span fits.

Key values are the exact curve's (float32), so every kept key is on the curve and
the user's key poses, always kept, are reached exactly.
"""

import numpy as np

from .hermite import segment_values

__all__ = ["ExactCurve", "fit_keys", "LAMBDA_GRID"]

# Handle lengths tried by the merging pass, in thirds of the interval. Their sum
# stays at most 3 (Blender shortens overlapping handles).
LAMBDA_GRID = np.array([0.4, 0.55, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.35, 1.5])


class ExactCurve:
    """The curve to key: candidate key times ``t`` (n,), values ``q`` (n, 4), one-sided
    slopes ``left``/``right`` (n, 4) per frame, and check times ``tc`` (m,) with the exact
    values ``qc`` (m, 4) there (unit, sign-continuous with ``q``)."""

    def __init__(self, t, q, left, right, tc, qc):
        self.t, self.q, self.left, self.right = t, q, left, right
        self.tc, self.qc = tc, qc
        self.q32 = q.astype(np.float32).astype(np.float64)


def _f32(v):
    return np.asarray(v, dtype=np.float32).astype(np.float64)


def _span_closeness(c, a, b, lam_r, lam_l, stride=1):
    """Worst ``|held·exact| / ‖held‖`` (the cosine of half the largest angle) in the span
    a → b, for each pair of handle lengths (G,), at every ``stride``-th check time. A
    threshold on it is a threshold on the angle, without computing one per check time."""
    i0 = np.searchsorted(c.tc, c.t[a], side="right")
    i1 = np.searchsorted(c.tc, c.t[b], side="left")
    if i1 <= i0:
        return np.ones(len(lam_r))
    tc, qc = c.tc[i0:i1:stride], c.qc[i0:i1:stride]
    ta, tb = c.t[a], c.t[b]
    d = (tb - ta) / 3.0
    rx, lx = _f32(ta + lam_r * d)[:, None], _f32(tb - lam_l * d)[:, None]          # (G, 1)
    ry = _f32(c.q[a] + (lam_r * d)[:, None] * c.right[a])[:, None, :]              # (G, 1, 4)
    ly = _f32(c.q[b] - (lam_l * d)[:, None] * c.left[b])[:, None, :]
    held = segment_values((_f32(ta), rx, lx, _f32(tb)), (c.q32[a], ry, ly, c.q32[b]), tc[None])
    dots = np.abs(np.einsum("gmc,mc->gm", held, qc)) / np.linalg.norm(held, axis=-1)
    return dots.min(axis=1)


def _fits(c, a, b, cos_tol):
    return _span_closeness(c, a, b, np.ones(1), np.ones(1))[0] >= cos_tol


def _reach(c, a, hi, tol, guess):
    """Farthest b in (a, hi] whose span from a fits (a + 1 if none does)."""
    if _fits(c, a, hi, tol):
        return hi
    ok, step = a + 1, max(1, guess // 2)
    bad = hi
    while True:                               # doubling
        b = min(a + step, hi)
        if b >= bad:
            break
        if _fits(c, a, b, tol):
            ok = b
            step *= 2
        else:
            bad = b
            break
    while bad - ok > 1:                       # bisection
        mid = (ok + bad) // 2
        if _fits(c, a, mid, tol):
            ok = mid
        else:
            bad = mid
    return ok


def _best_lambdas(c, a, b, cos_tol):
    """Handle lengths for the span a → b that fit it, or None.

    Skipped when the span with ``λ = 1`` is more than three tolerances off (the handle
    lengths cannot bring it back); else the grid is ranked at every fourth check time
    and its best three pairs are checked at all of them.
    """
    half_err = np.arccos(min(_span_closeness(c, a, b, np.ones(1), np.ones(1))[0], 1.0))
    if half_err > 3.0 * np.arccos(cos_tol):
        return None
    lr, ll = np.meshgrid(LAMBDA_GRID, LAMBDA_GRID, indexing="ij")
    lr, ll = lr.ravel(), ll.ravel()
    best = np.argsort(-_span_closeness(c, a, b, lr, ll, stride=4))[:3]
    close = _span_closeness(c, a, b, lr[best], ll[best])
    k = int(np.argmax(close))
    return (float(lr[best[k]]), float(ll[best[k]])) if close[k] >= cos_tol else None


def fit_keys(curve, tolerance_deg, must_keep=()):
    """Indices of the samples to key and the handle lengths at each kept key.

    Parameters
    ----------
    curve : ExactCurve
    tolerance_deg : float, > 0
    must_keep : iterable of int, always kept (the key poses); spans never cross them

    Returns
    -------
    keep : ndarray of int, shape (k,), sorted, first and last sample included
    lam_left, lam_right : ndarray, shape (k,), handle lengths in thirds of the interval
    """
    n = len(curve.t)
    if n <= 2:
        keep = np.arange(n)
        return keep, np.ones(n), np.ones(n)
    if tolerance_deg <= 0:
        raise ValueError(f"tolerance_deg must be > 0 for a sparse fit, got {tolerance_deg:g}")
    tol = float(np.cos(np.radians(tolerance_deg) / 2.0))      # |q·p| ≥ cos(angle / 2)
    stops = sorted({0, n - 1, *(int(i) for i in must_keep if 0 <= i < n)})
    forced = set(stops)
    keep = [0]
    for hi in stops[1:]:
        guess = 8
        while keep[-1] < hi:
            a = keep[-1]
            if hi == a + 1:                   # a neighbour: nothing to fit (every frame a key pose)
                keep.append(hi)
                continue
            b = _reach(curve, a, hi, tol, guess)
            guess = 2 * (b - a)
            keep.append(b)
    lam_l, lam_r = {k: 1.0 for k in keep}, {k: 1.0 for k in keep}
    i = 1
    while i < len(keep) - 1:                  # merging with fitted handle lengths
        if keep[i] in forced:
            i += 1
            continue
        a, b = keep[i - 1], keep[i + 1]
        fitted = _best_lambdas(curve, a, b, tol)
        if fitted is not None:
            del keep[i]
            lam_r[a], lam_l[b] = fitted
        else:
            i += 1
    keep = np.array(keep)
    return keep, np.array([lam_l[k] for k in keep]), np.array([lam_r[k] for k in keep])
