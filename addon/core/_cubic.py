"""Blender's ``findzero`` + ``solve_cubic`` (``blenkernel/intern/fcurve.cc``) in bulk: the
Bezier parameter at which a segment's frame cubic reaches each time (numpy only).

The cubic's coefficients are float expressions of the handle frames, then double; the
roots are solved in closed form in double (Cardano, or trigonometric for three real
roots), rounded to float, and the first in [-1e-10, 1.000001] in C order is taken. The
segment parts that do not depend on the time come from ``_bezier.segments``.
"""

import numpy as np

__all__ = ["findzero", "repeats"]

_LO, _HI = np.float32(-1.0e-10), np.float32(1.000001)    # the roots solve_cubic accepts


def _cbrt(v):
    """Blender's ``sqrt3d``: ``exp(log|v| / 3)`` with the sign of ``v``, 0 at 0."""
    return np.where(v == 0.0, 0.0, np.copysign(np.exp(np.log(np.abs(v)) / 3.0), v))


def _accept(u, found, at, *roots):
    """``u[at]``, ``found[at]``: the first of ``roots`` (float32, C order) in [-1e-10, 1.000001]."""
    r = roots[0].astype(np.float32)
    ok = (r >= _LO) & (r <= _HI)
    for s in roots[1:]:
        s = s.astype(np.float32)
        take = ~ok & (s >= _LO) & (s <= _HI)
        r = np.where(take, s, r)
        ok |= take
    u[at], found[at] = r, ok


def _part(i, *arrays):
    """``arrays`` at the indices ``i`` (None: all of them)."""
    return arrays if i is None else tuple(a[i] for a in arrays)


_REUSE = 4          # times per solve below which looking for repeats does not pay


def repeats(seg, j, t):
    """Blocks of times whose solves repeat: ``[(i0, i1, m)]``, each ``t[i0:i1]`` lying in
    ``(i1 - i0) // m`` consecutive segments of one frame cubic (the same bits of ``c1``, ``c2``,
    ``c3``) with ``m`` times each at the same float offsets ``q0 - t``, so that the parameters of
    the first ``m`` times serve them all; and the indices of the times in no block. None where
    that would not save solves (``j`` unsorted, or fewer than :data:`_REUSE` times per solve).

    A dense bake keys every frame with handles at thirds: within a float32 binade every segment
    has the same cubic, and the check times sit at the same offsets in each.
    """
    n = len(t)
    if n < 256 or not (j[1:] >= j[:-1]).all():
        return None
    starts = np.concatenate(([0], np.flatnonzero(j[1:] != j[:-1]) + 1))
    counts = np.diff(np.append(starts, n))
    js = j[starts]
    shape = np.stack([seg["c1"][js], seg["c2"][js], seg["c3"][js]], axis=1).view(np.int64)
    new = np.ones(len(js), dtype=bool)
    new[1:] = (shape[1:] != shape[:-1]).any(axis=1) | (counts[1:] != counts[:-1])
    first = np.flatnonzero(new)
    if counts[first].sum() * _REUSE > n:
        return None
    blocks, rest = [], []
    for g0, g1 in zip(first, np.append(first[1:], len(js))):
        i0, m = int(starts[g0]), int(counts[g0])
        i1 = i0 + m * int(g1 - g0)
        off = (seg["q0"][js[g0:g1], None] - t[i0:i1].reshape(-1, m)).view(np.int32)
        if (off == off[0]).all():
            blocks.append((i0, i1, m))
        else:
            rest.append(np.arange(i0, i1))
    return blocks, (np.concatenate(rest) if rest else np.zeros(0, dtype=np.int64))


def findzero(seg, j, t):
    """``findzero`` + ``solve_cubic``: the first accepted parameter per time, and whether there is one."""
    c0, c3 = (seg["q0"][j] - t).astype(np.float64), seg["c3"][j]
    u, found = np.zeros(len(t), dtype=np.float32), np.zeros(len(t), dtype=bool)
    cub = c3 != 0.0
    ic = None if cub.all() else np.flatnonzero(cub)
    if ic is None or ic.size:
        jc, c0c, c3c = _part(ic, j, c0, c3)
        a = seg["a"][jc]
        q = (seg["k"][jc] + c0c / c3c) / 2
        d = q * q + seg["p3"][jc]
        at = np.arange(len(t)) if ic is None else ic
        one, zero = d > 0.0, d == 0.0
        three = ~(one | zero)                      # three real roots (trigonometric), NaN included
        r = None if one.all() else np.flatnonzero(one)
        if r is None or r.size:                    # one real root (Cardano)
            qr, dr, ar = _part(r, q, d, a)
            s = np.sqrt(dr)
            _accept(u, found, _part(r, at)[0], _cbrt(-qr + s) + _cbrt(-qr - s) - ar)
        r = np.flatnonzero(zero)
        if r.size:
            tz = _cbrt(-q[r])
            _accept(u, found, at[r], 2 * tz - a[r], -tz - a[r])
        r = np.flatnonzero(three)
        if r.size:
            phi = np.arccos(-q[r] / np.sqrt(-seg["p3"][jc[r]]))
            tp, pc = seg["tp"][jc[r]], np.cos(phi / 3)
            qc = np.sqrt(3 - 3 * pc * pc)
            ar = a[r]
            _accept(u, found, at[r], 2 * tp * pc - ar, -tp * (pc + qc) - ar, -tp * (pc - qc) - ar)
    if ic is None:
        return u, found
    i = np.flatnonzero(~cub)
    c0, c1, c2 = c0[i], seg["c1"][j[i]], seg["c2"][j[i]]
    disc = c1 * c1 - 4 * c2 * c0                   # quadratic
    r = np.flatnonzero((c2 != 0.0) & (disc > 0))
    s = np.sqrt(disc[r])
    _accept(u, found, i[r], (-c1[r] - s) / (2 * c2[r]), (-c1[r] + s) / (2 * c2[r]))
    r = np.flatnonzero((c2 != 0.0) & (disc == 0))
    _accept(u, found, i[r], -c1[r] / (2 * c2[r]))
    r = np.flatnonzero((c2 == 0.0) & (c1 != 0.0))  # linear, then constant
    _accept(u, found, i[r], -c0[r] / c1[r])
    r = np.flatnonzero((c2 == 0.0) & (c1 == 0.0) & (c0 == 0.0))
    _accept(u, found, i[r], np.zeros(r.size))
    return u, found
