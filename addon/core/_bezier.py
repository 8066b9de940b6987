"""Blender's Bezier segments (``fcurve_eval_keyframes_interpolate``) in bulk: each segment's
handle correction and float cubics, once, and their values at times (numpy only).

The segments are built by :func:`segments` (``BKE_fcurve_correct_bezpart``, the frame cubic of
``findzero`` and the value cubic of ``berekeny``, in float as Blender builds them);
:func:`values_at` solves the parameter (:mod:`._cubic`) and evaluates the value cubic in float,
no fused multiply-adds, solving once where the solves repeat. Used by :mod:`.fcurve_eval`.
"""

import numpy as np

from ._cubic import findzero, repeats

__all__ = ["segments", "values_at"]

_F = np.float32
_EPS = _F(np.finfo(np.float32).eps)      # FLT_EPSILON: the flat-segment shortcut
_TWO, _THREE = _F(2.0), _F(3.0)
_VALUES = 16384                          # float32 values a temporary (64 KiB: fresh megabytes cost page faults)


def segments(x, lx, rx, Y, LY, RY):
    """Every segment's flat test and float cubics after the handle correction, and the
    parts of ``solve_cubic`` that do not depend on the time."""
    v1x, v2x, v3x, v4x = x[:-1], rx[:-1], lx[1:], x[1:]
    v1y, v2y, v3y, v4y = Y[:, :-1], RY[:, :-1], LY[:, 1:], Y[:, 1:]
    flat = (np.abs(v1y - v4y) < _EPS) & (np.abs(v2y - v3y) < _EPS) & (np.abs(v3y - v4y) < _EPS)
    # BKE_fcurve_correct_bezpart: a handle longer than the segment shrinks to its length.
    h1x, h2x = v1x - v2x, v4x - v3x
    span, len1, len2 = v4x - v1x, np.abs(h1x), np.abs(h2x)
    long1, long2 = (len1 + len2 != 0) & (len1 > span), (len1 + len2 != 0) & (len2 > span)
    if long1.any():
        f1 = span / len1
        v2x, v2y = np.where(long1, v1x - f1 * h1x, v2x), np.where(long1, v1y - f1 * (v1y - v2y), v2y)
    if long2.any():
        f2 = span / len2
        v3x, v3y = np.where(long2, v4x - f2 * h2x, v3x), np.where(long2, v4y - f2 * (v4y - v3y), v3y)
    d = np.stack([v1y, _THREE * (v2y - v1y), _THREE * (v1y - _TWO * v2y + v3y),
                  v4y - v1y + _THREE * (v2y - v3y)])           # berekeny's, float: (4, C, n - 1)
    c1 = (_THREE * (v2x - v1x)).astype(np.float64)             # findzero's: float, then double
    c2 = (_THREE * (v1x - _TWO * v2x + v3x)).astype(np.float64)
    c3 = (v4x - v1x + _THREE * (v2x - v3x)).astype(np.float64)
    a, b = c2 / c3 / 3, c1 / c3                                # solve_cubic's a (after a /= 3), b
    p = b / 3 - a * a
    return dict(q0=v1x, flat=flat if flat.any() else None, d=d, c1=c1, c2=c2, c3=c3, a=a,
                p3=p * p * p, k=2 * a * a * a - a * b, tp=np.sqrt(-p))


def values_at(seg, j, t, dest=None):
    """Bezier segments ``j`` at times ``t``: (C, k) float32, or written into ``dest`` (C, k). Solves
    that repeat (:func:`._cubic.repeats`) are done once, their values broadcast over the block's
    segments: the same float operations."""
    found = None if dest is None else repeats(seg, j, t)
    if found is None:
        values = _values(seg, j, *findzero(seg, j, t))
        if dest is None:
            return values
        dest[...] = values
        return None
    blocks, rest = found
    solve = np.concatenate([np.arange(i0, i0 + m) for i0, _, m in blocks] + [rest])
    u, ok = findzero(seg, j[solve], t[solve])      # one solve for the first row of every block
    at = 0
    width = dest.shape[0]
    for b0, b1, m in blocks:
        rows = max(64, _VALUES // (m * width))       # rows a part: temporaries stay small
        for i0 in range(b0, b1, rows * m):
            i1 = min(b1, i0 + rows * m)
            js = j[i0:i1:m]
            d = np.take(seg["d"], js, axis=2)[:, :, None, :]            # (4, C, 1, rows)
            flat = None if seg["flat"] is None else np.take(seg["flat"], js, axis=1)[:, None, :]
            values = _values(seg, js, u[at:at + m, None], ok[at:at + m], d, flat)      # (C, m, rows)
            dest[:, i0:i1].reshape(width, -1, m)[...] = values.transpose(0, 2, 1)
        at += m
    if rest.size:
        dest[:, rest] = _values(seg, j[rest], u[at:], ok[at:])
    return None


def _values(seg, j, u, found, d=None, flat=None):
    """berekeny at parameters ``u`` (m,) of segments ``j`` (m,) (``found``: whether each has one):
    (C, m) float32; or at ``u`` (m, 1) of every segment of a block, its ``d`` (4, C, 1, rows) and
    ``flat`` (C, 1, rows) given: (C, m, rows)."""
    d0, d1, d2, d3 = np.take(seg["d"], j, axis=2) if d is None else d
    uu = u * u                                     # berekeny: c0 + t c1 + t t c2 + t t t c3, in float
    val = d0 + u * d1 + uu * d2 + uu * u * d3
    val[:, ~found] = 0.0
    if seg["flat"] is not None:                    # the flat shortcut: y1
        val = np.where(np.take(seg["flat"], j, axis=1) if flat is None else flat, d0, val)
    return val
