"""Blender's ``findzero`` + ``solve_cubic`` (``blenkernel/intern/fcurve.cc``) in bulk: the
Bezier parameter at which a segment's frame cubic reaches each time (numpy only).

The cubic's coefficients are float expressions of the handle frames, then double; the
roots are solved in closed form in double (Cardano, or trigonometric for three real
roots), rounded to float, and the first in [-1e-10, 1.000001] in C order is taken. The
segment parts that do not depend on the time come from ``_bezier.segments``.

The roots' exp, log, cos and acos are numpy's, except where the float32 rounding of a root
could depend on which library computed them: those few are solved again with the C
library's, which Blender calls (:mod:`._libm`). So the result is the C library's on every
CPU, whatever kernels numpy dispatches to.
"""

import numpy as np

from ._libm import C, EPS, NUMPY, ULPS, sqrt3d, sqrt3d_spread

__all__ = ["findzero", "repeats"]

_LO, _HI = np.float32(-1.0e-10), np.float32(1.000001)    # the roots solve_cubic accepts


def _cardano(q, d, a, lib):
    """One real root: ``sqrt3d(-q + √d) + sqrt3d(-q - √d) - a``; with numpy also its spread."""
    s = np.sqrt(d)
    (ca, la), (cb, lb) = sqrt3d(-q + s, lib), sqrt3d(-q - s, lib)
    root = ca + cb - a
    if not lib.vectorized:
        return (root,), None
    spread = sqrt3d_spread(ca, la)             # the two cube roots', then one rounding of each sum
    spread += sqrt3d_spread(cb, lb)
    spread += EPS * (np.abs(ca) + np.abs(cb) + np.abs(root) + np.abs(a))
    return (root,), (spread,)


def _double(q, a, lib):
    """d == 0: ``2 sqrt3d(-q) - a`` and ``-sqrt3d(-q) - a``; with numpy also their spreads."""
    tz, log = sqrt3d(-q, lib)
    roots = (2 * tz - a, -tz - a)
    if not lib.vectorized:
        return roots, None
    s = sqrt3d_spread(tz, log)
    return roots, tuple(k * s + EPS * (k * np.abs(tz) + np.abs(r) + np.abs(a)) for k, r in zip((2, 1), roots))


def _trigonometric(q, p3, tp, a, lib):
    """Three real roots, in ``solve_cubic``'s order; with numpy also their spreads."""
    phi = lib.acos(-q / np.sqrt(-p3))
    pc = lib.cos(phi / 3)
    qc = np.sqrt(3 - 3 * pc * pc)
    roots = (2 * tp * pc - a, -tp * (pc + qc) - a, -tp * (pc - qc) - a)
    if not lib.vectorized:
        return roots, None
    # acos and cos each ULPS off (|cos'| <= 1) and phi / 3 rounded: pc's spread; 3 - 3 pc² then moves
    # by 6 |pc| of it (and three roundings of at most 3), qc by sqrt's whole range over that.
    dpc = EPS * ((2 * ULPS + 1) * np.abs(phi) / 3 + 2 * ULPS * np.abs(pc))
    x = 3 - 3 * pc * pc
    dx = 6 * np.abs(pc) * dpc + 9 * EPS
    dqc = np.sqrt(x + dx) - np.sqrt(np.maximum(x - dx, 0.0)) + EPS * qc
    t = np.abs(tp)
    rounding = EPS * (2 * t * (np.abs(pc) + qc) + np.abs(a))
    return roots, (2 * t * dpc + rounding + EPS * np.abs(roots[0]),
                   t * (dpc + dqc) + rounding + EPS * np.abs(roots[1]),
                   t * (dpc + dqc) + rounding + EPS * np.abs(roots[2]))


def _solve(branch, args, u, found, at):
    """``branch``'s roots of the times ``at`` (its ``args`` theirs): with numpy, then again with the
    C library (:mod:`._libm`) where twice the libraries' spread could move a root's float32
    rounding; the first accepted root of each into ``u[at]``, ``found[at]``."""
    roots, spreads = branch(*args, NUMPY)
    unsure = None
    for r, s in zip(roots, spreads):
        s = 2 * s + 1e-300                         # never 0: subnormal ulps
        move = (r - s).astype(np.float32) != (r + s).astype(np.float32)      # NaN: solved again
        unsure = move if unsure is None else unsure | move
    i = np.flatnonzero(unsure)
    if i.size:
        exact, _ = branch(*(v[i] for v in args), C)
        roots = tuple(r.copy() for r in roots)
        for r, e in zip(roots, exact):
            r[i] = e
    _accept(u, found, at, *roots)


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
            _solve(_cardano, _part(r, q, d, a), u, found, _part(r, at)[0])
        r = np.flatnonzero(zero)
        if r.size:
            _solve(_double, (q[r], a[r]), u, found, at[r])
        r = np.flatnonzero(three)
        if r.size:
            _solve(_trigonometric, (q[r], seg["p3"][jc[r]], seg["tp"][jc[r]], a[r]), u, found, at[r])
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
