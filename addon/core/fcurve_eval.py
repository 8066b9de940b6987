"""Blender's keyframe F-curve evaluation (``fcurve.evaluate``), bit for bit, in bulk (numpy only).

As ``fcurve_eval_keyframes`` in ``blenkernel/intern/fcurve.cc`` (Blender's
source): float32 keys and times (clamped to ±FLT_MAX); the key search's 1e-4-frame threshold;
extrapolation; the handle correction; the frame cubic built in float, solved in closed form in
double (:mod:`._cubic`: first root in [-1e-10, 1.000001], none: 0.0); the value cubic in float, no fused
multiply-adds (:mod:`._bezier`). Sorted times between keys more than 3e-4 apart, all Bezier (what a
bake measures), take a path of their own: solves that repeat are done once, bit for bit the same.
CONSTANT, LINEAR and BEZIER keys, sorted as ``fcurve.update()`` leaves them. The
double exp, log, cos, acos are the C library's, as Blender's, on every CPU: numpy's where no
float32 root could depend on which library computed them, the C library's where one could
(:mod:`._libm`; numpy's kernels assumed within 8 units in the last place).
"""

import functools

import numpy as np

from ._bezier import segments, values_at

__all__ = ["CurveKeys", "evaluate", "evaluate_shared", "INTERPOLATIONS", "EXTRAPOLATIONS"]

INTERPOLATIONS = {"CONSTANT": 0, "LINEAR": 1, "BEZIER": 2}   # Blender's enum values (BEZT_IPO_*)
EXTRAPOLATIONS = ("CONSTANT", "LINEAR")

_F = np.float32
_THRESH = _F(0.0001)                     # the key search's threshold, a C float
_CONST, _LIN, _BEZ = 0, 1, 2
_CHUNK = 131072                          # values per pass (temporaries of megabytes cost page faults)


class CurveKeys:
    """One F-curve's keys as Blender stores them (float32 arrays).

    Parameters
    ----------
    x, y : array_like, shape (n,), key frames (non-decreasing) and values
    lx, ly, rx, ry : array_like, shape (n,), left and right handles
    interpolation : array_like, shape (n,), ints (0, 1, 2) or names ('CONSTANT', 'LINEAR',
        'BEZIER'); a key's interpolation governs the segment after it
    extrapolation : {'CONSTANT', 'LINEAR'}
    """

    def __init__(self, x, y, lx, ly, rx, ry, interpolation, extrapolation="CONSTANT"):
        (self.x, self.lx, self.rx), (self.y, self.ly, self.ry) = _keys((x, lx, rx), (y, ly, ry), 1)
        self.interpolation, self.extrapolation = _modes(interpolation, extrapolation, len(self.x))

    @classmethod
    def from_flat(cls, co, handle_left, handle_right, interpolation, extrapolation="CONSTANT"):
        """From ``foreach_get`` buffers: ``co``, ``handle_left``, ``handle_right`` (2n,) [x0, y0, x1, ...]."""
        co, hl, hr = (_f32(a, n).ravel() for a, n in zip((co, handle_left, handle_right), ("co", "handles", "handles")))
        return cls(co[0::2], co[1::2], hl[0::2], hl[1::2], hr[0::2], hr[1::2], interpolation, extrapolation)


def evaluate(keys, times):
    """``fcurve.evaluate(t)`` for every ``t`` in ``times`` (array_like, shape (m,), frames).

    Returns
    -------
    ndarray, shape (m,), float64 holding the float32 values
    """
    if not isinstance(keys, CurveKeys):
        raise ValueError(f"keys must be a CurveKeys, got {type(keys).__name__}")
    return _evaluate(keys.x, keys.lx, keys.rx, keys.y[None], keys.ly[None], keys.ry[None],
                     keys.interpolation, keys.extrapolation, _times(times))[:, 0]


def evaluate_shared(x, lx, rx, ys, lys, rys, interpolation, extrapolation, times):
    """``fcurve.evaluate`` of C curves that share key frames, handle frames and interpolation.

    The handle correction scales a handle by a factor of its frames alone, so the frame
    cubic, and the parameter solved from it, is the same for every channel: one solve.

    Parameters
    ----------
    x, lx, rx : array_like, shape (n,), key frames (non-decreasing), left and right handle frames
    ys, lys, rys : array_like, shape (n, C), key values, left and right handle values
    interpolation, extrapolation, times : as for :class:`CurveKeys` and :func:`evaluate`

    Returns
    -------
    ndarray, shape (m, C), float64 holding the float32 values
    """
    (x, lx, rx), (ys, lys, rys) = _keys((x, lx, rx), (ys, lys, rys), 2)
    ipo, ext = _modes(interpolation, extrapolation, len(x))
    return _evaluate(x, lx, rx, ys.T, lys.T, rys.T, ipo, ext, _times(times))


def _f32(a, name, dtype=np.float32):
    try:
        return np.asarray(a, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numbers: {exc}") from None


def _keys(frames, values, ndim):
    """Checked float32 frames (x, lx, rx), each (n,), and values, each (n,) or (n, C) by ``ndim``."""
    names = ("x", "lx", "rx") + (("y", "ly", "ry") if ndim == 1 else ("ys", "lys", "rys"))
    arrays = [_f32(a, name) for a, name in zip(frames + values, names)]
    x, n = arrays[0], len(np.atleast_1d(arrays[0]))
    cols = arrays[3].shape[1:2] if ndim == 2 else ()
    for i, (a, name) in enumerate(zip(arrays, names)):
        if a.shape != (n,) + (cols if i >= 3 else ()) or a.ndim != (ndim if i >= 3 else 1):
            raise ValueError(f"{name} must have shape {'(n, C)' if i >= 3 and ndim == 2 else '(n,)'}, "
                             f"n = {n} keys as in x, got {a.shape}")
    bad = np.flatnonzero(~(x[1:] >= x[:-1])) + 1
    if bad.size or np.isnan(x[:1]).any():
        i = int(bad[0]) if bad.size else 0
        raise ValueError(f"key frames must be sorted and not NaN, as fcurve.update() leaves them: "
                         f"x[{i}] = {x[i]:g}" + (f" after x[{i - 1}] = {x[i - 1]:g}" if i else ""))
    return arrays[:3], arrays[3:]


def _modes(ipo, ext, n):
    """Interpolation as enum ints (n,) and the extrapolation name, checked."""
    if not isinstance(ext, str) or ext not in EXTRAPOLATIONS:
        raise ValueError(f"extrapolation must be 'CONSTANT' or 'LINEAR', got {ext!r}")
    raw = np.asarray(ipo)
    if raw.shape != (n,):
        raise ValueError(f"interpolation must have shape ({n},), one per key, got {raw.shape}")
    if raw.dtype.kind in "USO":
        a = np.array([INTERPOLATIONS.get(str(v), -1) for v in raw], dtype=np.int64)
    elif raw.dtype.kind in "iu" or not raw.size:
        a = raw.astype(np.int64)
    else:
        raise ValueError(f"interpolation must be enum ints or names, got dtype {raw.dtype}")
    bad = np.flatnonzero((a < _CONST) | (a > _BEZ))               # the enum values are 0, 1, 2
    if bad.size:
        raise ValueError(f"interpolation[{int(bad[0])}] = {raw[bad[0]].item()!r} is not modelled: "
                         f"only CONSTANT (0), LINEAR (1) and BEZIER (2)")
    return a, ext


def _times(times):
    """float32 times, as ``fcurve.evaluate`` takes them: clamped to ±FLT_MAX (its RNA range), rounded."""
    t = _f32(times, "times", np.float64)
    if t.ndim > 1:
        raise ValueError(f"times must be 1-D, got shape {t.shape}")
    with np.errstate(over="ignore"):
        t32 = np.atleast_1d(t).astype(np.float32)
    big = np.isinf(t32)                            # beyond ±FLT_MAX (or infinite): clamped
    if big.any():
        t32[big] = np.clip(np.atleast_1d(t)[big], -np.finfo(np.float32).max, np.finfo(np.float32).max)
    return t32


def _evaluate(x, lx, rx, Y, LY, RY, ipo, ext, t):
    """The work, channels first: ``Y``, ``LY``, ``RY`` (C, n) float32. Returns (m, C) float64, the
    transposed view of a channel-major (C, m) array (each channel's values contiguous), written a
    pass at a time (no float32 copy of the whole: fresh megabytes cost page faults)."""
    Y, LY, RY = (np.ascontiguousarray(a) for a in (Y, LY, RY))
    n = len(x)
    out = np.empty((len(Y), len(t)))
    if n == 0 or len(Y) == 0:                      # no keys: evaluate gives 0.0 (no channels: nothing)
        out.fill(0.0)
        return out.T
    with np.errstate(all="ignore"):
        nan = np.isnan(t)
        if not nan.any() and (t[1:] >= t[:-1]).all():      # sorted times: before, inside, after are slices
            i0 = int(np.searchsorted(t, x[0], side="right"))
            i1 = max(i0, int(np.searchsorted(t, x[-1], side="left")))
            before, inside, after = slice(0, i0), slice(i0, i1), slice(i1, None)
        else:
            before = t <= x[0]
            after = ~before & (x[-1] <= t)
            inside = np.flatnonzero(~(before | after | nan))
            out[:, nan] = Y[:, :1]                 # the C search ends on key 0, a zero-length segment
        for part, e, step in ((before, 0, 1), (after, n - 1, -1)):
            tt = t[part]
            if tt.size:
                out[:, part] = _extrapolate(x, lx, rx, Y, LY, RY, ipo, ext, tt, e, step)
        tt = t[inside]
        seg = functools.cache(lambda: segments(x, lx, rx, Y, LY, RY))     # built once, if a Bezier needs it
        step = max(2048, _CHUNK // max(len(Y), 1))      # times per pass
        spaced = n > 2 and np.diff(x.astype(np.float64)).min() > 3e-4
        sorted_bezier = spaced and isinstance(inside, slice) and bool((ipo[:-1] == _BEZ).all())
        for i in range(0, len(tt), step):
            part = tt[i:i + step]
            if sorted_bezier:
                _sorted_bezier(x, Y, seg(), part, out[:, inside.start + i:inside.start + i + len(part)])
            elif isinstance(inside, slice):
                out[:, inside.start + i:inside.start + i + len(part)] = _interpolate(x, ipo, Y, seg, part, spaced)
            else:
                out[:, inside[i:i + step]] = _interpolate(x, ipo, Y, seg, part, spaced)
    return out.T


def _extrapolate(x, lx, rx, Y, LY, RY, ipo, ext, t, e, step):
    """``fcurve_eval_keyframes_extrapolate`` from end key ``e``, its neighbour at ``e + step``."""
    ye = Y[:, e:e + 1]
    if ipo[e] == _CONST or ext == "CONSTANT" or (ipo[e] == _LIN and len(x) == 1):
        return ye
    if ipo[e] == _LIN:
        fac, dy = x[e + step] - x[e], Y[:, e + step:e + step + 1] - ye
    else:                                          # Bezier: the outer handle's slope
        hx, hy = (lx[e], LY[:, e:e + 1]) if step > 0 else (rx[e], RY[:, e:e + 1])
        fac, dy = x[e] - hx, ye - hy
    return ye if fac == 0 else ye - (dy / fac) * (x[e] - t)


def _search(x, t):
    """``BKE_fcurve_bezt_binarysearch_index_ex(x, t, 0.0001)``, vectorized: (index, exact) per time."""
    n = len(x)
    hit = np.full(len(t), -1, dtype=np.int64)
    hit[np.abs(t - x[0]) <= _THRESH] = 0
    hit[(hit < 0) & (np.abs(t - x[-1]) <= _THRESH)] = n - 1
    start, end = np.zeros(len(t), dtype=np.int64), np.full(len(t), n, dtype=np.int64)
    out = (hit < 0) & ((t < x[0]) | (t > x[-1]))      # before or after the keys: 0 or n
    start[out], end[out] = np.where(t[out] > x[-1], n, 0), -1
    act = np.flatnonzero(hit < 0)
    for _ in range(2 * n):                         # the C loop's loop breaker
        act = act[start[act] <= end[act]]
        if not act.size:
            break
        s, e, tt = start[act], end[act], t[act]
        mid = s + (e - s) // 2
        mf = x[np.minimum(mid, n - 1)]
        eq = np.abs(tt - mf) <= _THRESH
        hit[act[eq]] = mid[eq]
        start[act], end[act] = np.where(tt > mf, mid + 1, s), np.where(tt < mf, mid - 1, e)
        act = act[~eq]
    return np.where(hit >= 0, hit, start), hit >= 0


def _sorted_bezier(x, Y, seg, t, dest):
    """:func:`_interpolate` of sorted times between keys > 3e-4 apart, every segment Bezier, into
    ``dest`` (C, k): the cubic of the segment each time falls in (hits too: their solves repeat),
    then the hits' keys."""
    k0, k1 = np.searchsorted(x, t[[0, -1]], side="left")      # the keys around this pass
    xs = x[k0 - 1:k1 + 1]
    ends = np.concatenate(([0], np.searchsorted(t, xs, side="right"), [len(t)]))
    j = np.repeat(np.arange(k0 - 2, k1 + 1), np.diff(ends))    # searchsorted(x, t, "left") - 1
    values_at(seg, j, t, dest)
    x64 = xs.astype(np.float64)                    # only times within 3e-4 of a key can hit it
    lo, hi = np.searchsorted(t, x64 - 3e-4, side="left"), np.searchsorted(t, x64 + 3e-4, side="right")
    count = hi - lo
    key = np.repeat(np.arange(k0 - 1, k1 + 1), count)
    near = np.repeat(lo - (np.cumsum(count) - count), count) + np.arange(len(key))
    hit = np.abs(t[near] - x[key]) <= _THRESH
    dest[:, near[hit]] = Y[:, key[hit]]


def _interpolate(x, ipo, Y, seg, t, spaced):
    """``fcurve_eval_keyframes_interpolate`` at times strictly inside the keys (``spaced``: keys
    more than 3e-4 apart): (C, k) float32."""
    if spaced:
        # Keys > 2 thresholds apart: only the two around t can match; the C search visits both.
        a = np.searchsorted(x, t, side="left")
        at_next, at_prev = np.abs(t - x[a]) <= _THRESH, np.abs(t - x[a - 1]) <= _THRESH
        exact = at_next | at_prev
        a[at_prev & ~at_next] -= 1
    else:
        a, exact = _search(x, t)
    if not exact.any():
        return _segment_values(x, ipo, Y, seg, a, t)
    out = np.empty((len(Y), len(t)), dtype=np.float32)
    out[:, exact] = Y[:, a[exact]]
    k = np.flatnonzero(~exact)
    if k.size:
        out[:, k] = _segment_values(x, ipo, Y, seg, a[k], t[k])
    return out


def _segment_values(x, ipo, Y, seg, nx, t):
    """Values inside the segments ending at keys ``nx`` (zero-length at key 0): (C, k) float32;
    ``seg()`` gives the Bezier segments (:func:`._bezier.segments`)."""
    j = np.maximum(nx - 1, 0)                      # segment j .. nx
    dur = x[nx] - x[j]
    kind = np.where(dur == 0, _CONST, ipo[j])
    bez = kind == _BEZ
    if bez.all():
        return values_at(seg(), j, t)
    out = np.empty((len(Y), len(t)), dtype=np.float32)
    i = np.flatnonzero(kind == _LIN)               # BLI_easing_linear_ease: c t / d + b
    out[:, i] = (Y[:, nx[i]] - Y[:, j[i]]) * (t[i] - x[j[i]]) / dur[i] + Y[:, j[i]]
    i = np.flatnonzero(kind == _CONST)
    out[:, i] = Y[:, j[i]]
    i = np.flatnonzero(bez)
    if i.size:
        out[:, i] = values_at(seg(), j[i], t[i])
    return out
