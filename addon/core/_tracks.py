"""Vectorized kernels behind :func:`sample`: segment lookup and chunked evaluation.

Each key-to-key segment is precomputed once as a great-circle *track*
``q(φ) = cos φ · q0 + sin φ · p`` with ``p ⟂ q0`` (so per sample only the phase ``φ``
is needed), and samples are evaluated in chunks small enough to stay in cache.
Measured on the 2-core development machine (numpy 2.4): float64 ``sin``/``cos`` cost
about 20 ns each but ``tan`` about 2-3 ns, so one ``tan(φ/2)`` gives both through
``cos φ = (1 − u²)/(1 + u²)`` and ``sin φ = 2u/(1 + u²)``; operations over a trailing
axis of length 4 cost several ns per row, so quaternions are kept component-major
``(4, n)``; and fresh multi-megabyte temporaries cost page faults, hence the
preallocated per-chunk buffers.
"""

import numpy as np

__all__ = ["great_circle", "segment_of", "Segments", "run_slerp", "run_squad", "CHUNK"]

CHUNK = 16384


def great_circle(q0, q1):
    """Track from ``q0`` to ``q1`` without shortening: ``p ⟂ q0`` and the angle ``θ``.

    ``cos θ · q0 + sin θ · p`` equals ``q1`` for unit inputs. ``θ = atan2(‖d‖, q0·q1)``
    with ``d = q1 − (q0·q1) q0`` is accurate for tiny and for large angles; where
    ``d`` vanishes (identical or antipodal inputs) ``p`` is any unit vector ⟂ ``q0``.

    Shapes: ``q0``, ``q1`` (..., 4) → ``p`` (..., 4), ``theta`` (...).
    """
    c = np.einsum("...i,...i->...", q0, q1)
    d = q1 - c[..., None] * q0
    dn = np.sqrt(np.einsum("...i,...i->...", d, d))
    theta = np.arctan2(dn, c)
    w, x, y, z = np.moveaxis(q0, -1, 0)
    fallback = np.stack([-x, w, -z, y], axis=-1)       # orthogonal to q0 by construction
    ok = dn > 1e-300
    p = np.where(ok[..., None], d / np.where(ok, dn, 1.0)[..., None], fallback)
    return p, theta


def segment_of(key_times, t):
    """Which segment each time falls in: ``key_times[i] ≤ t < key_times[i + 1]``.

    ``t`` is 1-D and already clipped to the key range. Returns a :class:`Segments`.
    Sorted times (the usual frame ranges) take an O(K log n) path that only finds
    where each segment starts in ``t``; unsorted times fall back to one binary
    search per sample, about 100 ns each.
    """
    n_seg = len(key_times) - 1
    if len(t) > 1 and np.all(t[1:] >= t[:-1]):
        cuts = np.searchsorted(t, key_times[1:-1], side="left")
        return Segments(bounds=np.concatenate(([0], cuts, [len(t)])))
    seg = np.searchsorted(key_times, t, side="right") - 1
    return Segments(seg=np.clip(seg, 0, n_seg - 1))


class Segments:
    """Per-chunk access to per-segment values, as scalars, repeats or gathers.

    Per-segment arrays (length S) are expanded to the samples of the current chunk.
    Within one segment the value is a scalar, which numpy broadcasts for free; sorted
    samples spanning several segments use ``np.repeat`` (about 0.4 ns a sample);
    only unsorted samples pay for ``np.take`` (about 2 ns a sample and array).
    """

    def __init__(self, seg=None, bounds=None):
        self.seg = seg
        self.bounds = bounds

    def spans(self, n):
        """The chunks ``(i0, i1)`` of the ``n`` samples, each at most :data:`CHUNK` long. Sorted samples
        in long segments (4096 or more a segment on average) are cut at the segment bounds too, so
        that each chunk lies in one segment and its values are scalars (no repeats)."""
        cuts = np.arange(0, n, CHUNK)
        if self.bounds is not None and len(self.bounds) > 2 and n >= (CHUNK // 4) * (len(self.bounds) - 1):
            cuts = np.union1d(cuts, self.bounds[:-1])
        ends = np.append(cuts[1:], n)
        return [(int(a), int(b)) for a, b in zip(cuts, ends) if b > a]

    def chunk(self, i0, i1):
        if self.bounds is None:
            self._g = self.seg[i0:i1]
            self._mode = "take"
            return
        b = self.bounds
        lo = int(np.searchsorted(b, i0, side="right")) - 1
        hi = int(np.searchsorted(b, i1 - 1, side="right")) - 1
        self._lo, self._hi = lo, hi
        if lo == hi:
            self._mode = "scalar"
        else:
            self._mode = "repeat"
            self._counts = np.diff(np.clip(b[lo:hi + 2], i0, i1))

    def __call__(self, values):
        """``values`` (S,) expanded to the chunk: a float or an array."""
        if self._mode == "scalar":
            return float(values[self._lo])
        if self._mode == "repeat":
            return np.repeat(values[self._lo:self._hi + 1], self._counts)
        return np.take(values, self._g)


def _phase_to_cs(phase, c, s, tmp):
    """``c = cos 2φ``, ``s = sin 2φ`` from the half phase ``φ`` with one ``tan``."""
    np.tan(phase, out=s)                  # s holds u = tan φ
    np.multiply(s, s, out=tmp)
    tmp += 1.0
    np.divide(2.0, tmp, out=c)            # c holds 2 / (1 + u²)
    s *= c                                # sin = 2u / (1 + u²)
    c -= 1.0                              # cos = (1 − u²)/(1 + u²) = 2/(1 + u²) − 1


def _track_point(out, seg, c, s, base, perp, tmp):
    """``out[k] = c · base[k] + s · perp[k]`` for the 4 components, per segment."""
    for k in range(4):
        np.multiply(c, seg(base[k]), out=out[k])
        np.multiply(s, seg(perp[k]), out=tmp)
        out[k] += tmp


def _buffers(m, count):
    return [np.empty(m) for _ in range(count)]


def run_slerp(out, t, seg, t0, half_rate, q0, p):
    """Piecewise SLERP into ``out`` (4, n): the half phase is ``(t − t0)·half_rate``.

    ``seg`` is a :class:`Segments`; ``q0``, ``p`` are component-major (4, S) tracks,
    ``t0``, ``half_rate`` (S,).
    """
    offset = t0 * half_rate
    n = len(t)
    bufs = _buffers(min(CHUNK, n), 4)
    for i0, i1 in seg.spans(n):
        ph, c, s, tmp = (b[:i1 - i0] for b in bufs)
        seg.chunk(i0, i1)
        np.multiply(t[i0:i1], seg(half_rate), out=ph)
        ph -= seg(offset)
        _phase_to_cs(ph, c, s, tmp)
        _track_point(out[:, i0:i1], seg, c, s, q0, p, tmp)


def run_squad(out, t, seg, t0, inv_h, half1, q0, p, half2, a0, ap):
    """Piecewise SQUAD into ``out`` (4, n).

    Per segment ``i`` with local parameter ``u = (t − t0)·inv_h``: the key track
    ``A(u)`` (``q0``, ``p``, half angle ``half1``), the control track ``B(u)`` (``a0``,
    ``ap``, ``half2``), then ``slerp(A, B, 2u(1 − u))`` without shortening (Shoemake).
    """
    offset = t0 * inv_h
    n = len(t)
    m = min(CHUNK, n)
    bufs = _buffers(m, 8)
    A = np.empty((4, m))
    B = np.empty((4, m))
    for i0, i1 in seg.spans(n):
        k = i1 - i0
        u, x, c, s, tmp, h, dot, dn = (b[:k] for b in bufs)
        Ak, Bk = A[:, :k], B[:, :k]
        seg.chunk(i0, i1)
        np.multiply(t[i0:i1], seg(inv_h), out=u)
        u -= seg(offset)
        for half, base, perp, dest in ((half1, q0, p, Ak), (half2, a0, ap, Bk)):
            np.multiply(u, seg(half), out=x)
            _phase_to_cs(x, c, s, tmp)
            _track_point(dest, seg, c, s, base, perp, tmp)
        np.subtract(1.0, u, out=h)            # h = 2u(1 − u)
        h *= u
        h *= 2.0
        # Third slerp, per sample: d = B − (A·B) A, θ = atan2(‖d‖, A·B).
        np.multiply(Ak[0], Bk[0], out=dot)
        for j in range(1, 4):
            np.multiply(Ak[j], Bk[j], out=tmp)
            dot += tmp
        dn.fill(0.0)
        for j in range(4):
            np.multiply(Ak[j], dot, out=tmp)
            Bk[j] -= tmp                      # Bk now holds d
            np.multiply(Bk[j], Bk[j], out=tmp)
            dn += tmp
        np.sqrt(dn, out=dn)
        np.arctan2(dn, dot, out=x)
        x *= h
        x *= 0.5
        _phase_to_cs(x, c, s, tmp)
        np.maximum(dn, 1e-300, out=dn)        # d = 0 there, so s·d/dn stays 0
        s /= dn
        dest = out[:, i0:i1]
        for j in range(4):
            np.multiply(Ak[j], c, out=dest[j])
            np.multiply(Bk[j], s, out=tmp)
            dest[j] += tmp
