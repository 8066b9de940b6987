"""glTF rotation curves: the specification's sampler evaluator, Blender Bezier keys as CUBICSPLINE.

numpy only. Conventions of this module: quaternions scalar-first ``(w, x, y, z)`` as everywhere
in the core; glTF stores ``(x, y, z, w)`` (:func:`to_gltf_order`, :func:`from_gltf_order`).

- :func:`evaluate_sampler` plays one animation sampler as the glTF 2.0 specification defines it
  (Appendix C): STEP holds; LINEAR interpolates component-wise, or by slerp (the short way) for
  rotations; CUBICSPLINE is the component-wise cubic Hermite with the tangents scaled by the
  interval (seconds), normalized for rotations. Before the first key and after the last the end
  value holds.
- :func:`bezier_to_cubicspline`: Blender Bezier keys whose handles sit a third of the neighbouring
  interval along (the bake's keys) *are* a CUBICSPLINE: in and out tangents are the handles'
  slopes. LINEAR segments are Hermite segments with the chord's slope at both ends.
- :func:`refit_at_thirds`: keys whose handles are not at thirds (the sparse fit's λ ≠ 1) play
  differently as a CUBICSPLINE; this refits each segment's two tangents by least squares on the
  Bezier curve and splits a segment where it stays over the tolerance (the keys that costs).
- :func:`make_continuous_keys` negates a key with its tangents; :func:`opposite_neighbours`
  finds neighbouring keys on opposite hemispheres (negative dot).
"""

import numpy as np

__all__ = ["evaluate_sampler", "bezier_to_cubicspline", "handles_at_thirds", "refit_at_thirds",
           "evaluate_bezier", "make_continuous_keys", "opposite_neighbours", "angle_deg",
           "to_gltf_order", "from_gltf_order", "linear_samples", "INTERPOLATIONS"]

INTERPOLATIONS = ("STEP", "LINEAR", "CUBICSPLINE")
# How far (in thirds) a handle may sit from a third of its interval and still be written as it is:
# float32 storage moves baked handles by about 1e-6.
THIRDS_SLACK = 1e-4


def to_gltf_order(q):
    q = np.asarray(q, dtype=np.float64)
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)


def from_gltf_order(q):
    q = np.asarray(q, dtype=np.float64)
    return np.concatenate([q[..., 3:], q[..., :3]], axis=-1)


def _unit(q):
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def angle_deg(a, b):
    """Rotation angle (degrees) between unit-normalized quaternions ``a`` and ``b`` (q and −q equal),
    as ``4 asin(|a ∓ b| / 2)``, precise at small angles."""
    a, b = _unit(np.asarray(a, float)), _unit(np.asarray(b, float))
    s = np.where(np.einsum("...i,...i->...", a, b)[..., None] < 0, -1.0, 1.0)
    chord = np.linalg.norm(a - s * b, axis=-1)
    return np.degrees(4.0 * np.arcsin(np.clip(chord / 2.0, 0.0, 1.0)))


def _segments(times, t):
    """Index k of the segment [times[k], times[k+1]] holding each ``t`` and its parameter s."""
    n = len(times)
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, max(n - 2, 0))
    if n < 2:
        return k, np.zeros(len(t))
    td = times[k + 1] - times[k]
    s = np.clip((t - times[k]) / np.where(td > 0, td, 1.0), 0.0, 1.0)
    return k, s


def evaluate_sampler(times, values, interpolation, t, rotation=True):
    """A glTF animation sampler at times ``t`` (seconds): array (m, C).

    ``times`` (n,) the input accessor; ``values`` the output accessor as (n, C) for STEP and
    LINEAR, (n, 3, C) ``[in-tangent, value, out-tangent]`` for CUBICSPLINE (or flat, reshaped);
    ``rotation``: the component order is glTF's (x, y, z, w) and the result is normalized.
    """
    times = np.asarray(times, dtype=np.float64)
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    v = np.asarray(values, dtype=np.float64)
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"unknown interpolation {interpolation!r}: glTF has {', '.join(INTERPOLATIONS)}")
    n = len(times)
    if interpolation == "CUBICSPLINE":
        v = v.reshape(n, 3, -1)
        a, p, b = v[:, 0], v[:, 1], v[:, 2]
    else:
        p = v.reshape(n, -1)
    k, s = _segments(times, t)
    if n < 2:
        out = np.repeat(p[:1], len(t), axis=0)
    elif interpolation == "STEP":
        out = p[np.where(t >= times[k + 1], k + 1, k)]
    elif interpolation == "LINEAR":
        p0, p1 = p[k], p[k + 1]
        if rotation:
            out = _slerp_spec(p0, p1, s)
        else:
            out = p0 + s[:, None] * (p1 - p0)
    else:
        td = (times[k + 1] - times[k])[:, None]
        s_ = s[:, None]
        s2, s3 = s_ * s_, s_ * s_ * s_
        out = ((2 * s3 - 3 * s2 + 1) * p[k] + td * (s3 - 2 * s2 + s_) * b[k]
               + (-2 * s3 + 3 * s2) * p[k + 1] + td * (s3 - s2) * a[k + 1])
    before, after = t <= times[0], t >= times[-1]
    out = np.where(before[:, None], p[0], np.where(after[:, None], p[-1], out))
    return _unit(out) if rotation else out


def _slerp_spec(a, b, s):
    """The specification's slerp: ``d = a·b``, angle ``acos|d|``, ``b`` taken with the sign of ``d``
    (the short way); a plain lerp where the two are (numerically) one rotation."""
    d = np.einsum("ij,ij->i", a, b)
    sign = np.where(d < 0, -1.0, 1.0)[:, None]
    ang = np.arccos(np.clip(np.abs(d), 0.0, 1.0))[:, None]
    sa = np.sin(ang)
    small = sa < 1e-9
    safe = np.where(small, 1.0, sa)
    s_ = s[:, None]
    w0 = np.where(small, 1.0 - s_, np.sin(ang * (1.0 - s_)) / safe)
    w1 = np.where(small, s_, np.sin(ang * s_) / safe)
    return w0 * a + sign * w1 * b


# Blender Bezier keys -------------------------------------------------------------------------------

def handles_at_thirds(x, lx, rx, ipo=None):
    """Whether every Bezier segment's two handles sit a third of the interval along (within
    :data:`THIRDS_SLACK` of a third); LINEAR segments (``ipo`` False where not Bezier) need none.
    ``lx``, ``rx``: (n,) shared, or (n, C) per channel (float32 storage may round them apart)."""
    x = np.asarray(x, np.float64)
    lx, rx = (np.asarray(a, np.float64).reshape(len(x), -1) for a in (lx, rx))
    if len(x) < 2:
        return True
    h = np.diff(x)[:, None]
    lam_r = (rx[:-1] - x[:-1, None]) / (h / 3.0)
    lam_l = (x[1:, None] - lx[1:]) / (h / 3.0)
    bez = np.ones(len(h), bool) if ipo is None else np.asarray(ipo, bool)[:-1]
    off = np.maximum(np.abs(lam_r - 1.0), np.abs(lam_l - 1.0)).max(axis=1)
    return bool((off[bez] <= THIRDS_SLACK).all())


def bezier_to_cubicspline(x, y, lx, ly, rx, ry, fps, bezier=None):
    """Blender Bezier keys (frames ``x`` (n,), values ``y`` (n, C), handles) as a CUBICSPLINE:
    ``(times (n,) seconds, values (n, C), in_tangents (n, C), out_tangents (n, C))``, tangents per
    second. ``bezier`` (n,) bool: the segment starting at the key is Bezier (default all); a LINEAR
    one gets the chord's slope at both of its ends. Exact where :func:`handles_at_thirds`."""
    x = np.asarray(x, np.float64)
    y, ly, ry = (np.asarray(a, np.float64).reshape(len(x), -1) for a in (y, ly, ry))
    n = len(x)
    lx, rx = (np.asarray(a, np.float64).reshape(n, -1) for a in (lx, rx))      # shared (n,) or per channel
    bez = np.ones(n, bool) if bezier is None else np.asarray(bezier, bool)
    out_t = (ry - y) / np.where(rx - x[:, None] > 0, rx - x[:, None], 1.0)
    in_t = (y - ly) / np.where(x[:, None] - lx > 0, x[:, None] - lx, 1.0)
    if n > 1:
        chord = np.diff(y, axis=0) / np.diff(x)[:, None]
        lin = ~bez[:-1]
        out_t[:-1][lin] = chord[lin]
        in_t[1:][lin] = chord[lin]
    out_t[-1] = 0.0 if n == 1 else out_t[-1]
    return x / fps, y, in_t * fps, out_t * fps


def _solve_s(x0, x1, x2, x3, t):
    """Bezier parameter s with x(s) = t on a monotone x cubic (bisection, then Newton)."""
    lo, hi = np.zeros_like(t), np.ones_like(t)
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        left = _bez(x0, x1, x2, x3, mid) < t
        lo, hi = np.where(left, mid, lo), np.where(left, hi, mid)
    s = 0.5 * (lo + hi)
    for _ in range(3):
        d = _bez_ds(x0, x1, x2, x3, s)
        s = np.clip(s - (_bez(x0, x1, x2, x3, s) - t) / np.where(np.abs(d) > 1e-12, d, 1e-12), 0.0, 1.0)
    return s


def _bez(p0, p1, p2, p3, s):
    u = 1.0 - s
    return u * u * u * p0 + 3 * u * u * s * p1 + 3 * u * s * s * p2 + s * s * s * p3


def _bez_ds(p0, p1, p2, p3, s):
    u = 1.0 - s
    return 3 * u * u * (p1 - p0) + 6 * u * s * (p2 - p1) + 3 * s * s * (p3 - p2)


def evaluate_bezier(x, y, lx, ly, rx, ry, t):
    """Blender's Bezier keys at frames ``t`` in float64 (no handle correction; ends held):
    ``(values (m, C), slopes per frame (m, C))``."""
    x, lx, rx = (np.asarray(a, np.float64) for a in (x, lx, rx))
    y, ly, ry = (np.asarray(a, np.float64).reshape(len(x), -1) for a in (y, ly, ry))
    t = np.atleast_1d(np.asarray(t, np.float64))
    k = np.clip(np.searchsorted(x, t, side="right") - 1, 0, len(x) - 2)
    tt = np.clip(t, x[0], x[-1])
    s = _solve_s(x[k], rx[k], lx[k + 1], x[k + 1], tt)[:, None]
    p = (y[k], ry[k], ly[k + 1], y[k + 1])
    val = _bez(*p, s)
    dx = _bez_ds(x[k][:, None], rx[k][:, None], lx[k + 1][:, None], x[k + 1][:, None], s)
    slope = _bez_ds(*p, s) / np.where(np.abs(dx) > 1e-12, dx, 1e-12)
    return val, slope


def _hermite_basis(s):
    s2, s3 = s * s, s * s * s
    return 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2


def refit_at_thirds(x, y, lx, ly, rx, ry, tolerance_deg, per_segment=32, max_keys=10000):
    """CUBICSPLINE keys (frames) that play Blender's Bezier keys within ``tolerance_deg``, where the
    handles are not at thirds. Each segment keeps its end values and gets the two tangents that fit
    it best (least squares, component-wise on the Bezier values); a segment over the tolerance is
    split at its worst time (a new key on the Bezier curve). Returns ``(frames, values, in_tangents,
    out_tangents, largest_deg)``, tangents per frame."""
    knots = list(np.asarray(x, np.float64))
    args = (x, y, lx, ly, rx, ry)
    while True:
        kt = np.array(knots)
        v, _ = evaluate_bezier(*args, kt)
        v[np.searchsorted(kt, x)] = np.asarray(y, np.float64).reshape(len(x), -1)
        n, c = v.shape
        a_t, b_t = np.zeros((n, c)), np.zeros((n, c))
        worst, split = 0.0, []
        s = (np.arange(per_segment) + 0.5) / per_segment
        h00, h10, h01, h11 = _hermite_basis(s)
        for i in range(n - 1):
            td = kt[i + 1] - kt[i]
            ts = kt[i] + s * td
            target, _ = evaluate_bezier(*args, ts)
            rhs = target - h00[:, None] * v[i] - h01[:, None] * v[i + 1]
            m = np.column_stack([h10 * td, h11 * td])
            sol, *_ = np.linalg.lstsq(m, rhs, rcond=None)
            b_t[i], a_t[i + 1] = sol[0], sol[1]
            fit = h00[:, None] * v[i] + m @ sol + h01[:, None] * v[i + 1]
            err = angle_deg(fit, target)
            worst = max(worst, float(err.max()))
            if err.max() > tolerance_deg:
                split.append(ts[int(np.argmax(err))])
        if not split or len(knots) + len(split) > max_keys:
            return kt, v, a_t, b_t, worst
        knots = sorted(knots + split)


def make_continuous_keys(values, in_tangents=None, out_tangents=None):
    """Keys on one hemisphere after another: where a key's dot with the previous one is negative
    it is negated **with its tangents** (the flipped curve is the same rotation). Returns copies."""
    v = np.array(values, dtype=np.float64)
    a = None if in_tangents is None else np.array(in_tangents, dtype=np.float64)
    b = None if out_tangents is None else np.array(out_tangents, dtype=np.float64)
    sign = np.ones(len(v))
    for i in range(1, len(v)):
        sign[i] = -sign[i - 1] if np.dot(v[i], v[i - 1]) < 0 else sign[i - 1]
    v *= sign[:, None]
    if a is not None:
        a *= sign[:, None]
    if b is not None:
        b *= sign[:, None]
    return v, a, b


def opposite_neighbours(values):
    """Indices i where keys i and i+1 lie on opposite hemispheres (negative dot)."""
    v = np.asarray(values, dtype=np.float64)
    if len(v) < 2:
        return np.zeros(0, int)
    return np.flatnonzero(np.einsum("ij,ij->i", v[1:], v[:-1]) < 0)


def linear_samples(times, values, tolerance_deg, keep=()):
    """The fewest samples (a subset of ``times``, (m,), with unit ``values`` (m, 4)) whose slerp (the
    specification's LINEAR) stays within ``tolerance_deg`` of every one of ``values``: ``keep``
    (indices, the ends always) and then, segment by segment, the worst sample until none is over.
    Returns the sorted indices chosen."""
    t, q = np.asarray(times, np.float64), _unit(np.asarray(values, np.float64))
    chosen = sorted({0, len(t) - 1, *(int(i) for i in keep)})
    stack = list(zip(chosen[:-1], chosen[1:]))
    while stack:
        i, j = stack.pop()
        if j - i < 2:
            continue
        s = (t[i + 1:j] - t[i]) / (t[j] - t[i])
        err = angle_deg(_slerp_spec(np.repeat(q[i:i + 1], len(s), 0), np.repeat(q[j:j + 1], len(s), 0), s),
                        q[i + 1:j])
        if err.max() > tolerance_deg:
            m = i + 1 + int(np.argmax(err))
            chosen.append(m)
            stack += [(i, m), (m, j)]
    return np.array(sorted(chosen))
