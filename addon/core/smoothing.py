"""Smoothing a recording within a bound: few spline knots, refined where needed (numpy only).

A recording is a pose on (nearly) every frame with jitter. The smoothed track is a C1
cubic Hermite spline (:mod:`.spline_fit`) fitted by least squares to the recording at
its frames, on knots chosen among those frames:

1. start with a knot every :data:`START_SPACING` frames;
2. fit, then split (a knot at the middle frame) every segment where the spline departs
   from the recording by more than the bound at a check time (the recording
   interpolated between its frames, 8 check times a frame or more), or where the
   residual is more than the jitter explains (a chi-square test of the segment's mean
   squared residual against the noise level, estimated once from the recording's
   second differences, robustly: the median);
3. repeat until no segment is split.

Rotations are fitted as unit quaternions in R⁴ (sign-continuous) and normalized: the
fit is the same whatever the frame of reference (a fixed rotation of the recording is
an orthogonal map of R⁴ and rotates the fit with it), so it has no preferred axes and no
gimbal lock, unlike smoothing Euler channels. The knots are the keys: Blender's Bezier
keys with handles a third of the interval along the slopes evaluate exactly this spline
(:mod:`.hermite`), and normalize it as the fit does.
"""

import numpy as np

from ._checks import as_times
from .algebra import normalize
from .metrics import angular_velocity
from .rotation import make_continuous
from .spline_fit import fit

__all__ = ["START_SPACING", "Smoothed", "smooth", "smooth_rotations", "smooth_locations",
           "noise_level", "rms_angular_acceleration"]

# Knot spacing (samples) the refinement starts from.
START_SPACING = 64
# Segments shorter than this many samples are split only for the bound, not for the noise test.
_NOISE_MIN_SAMPLES = 6
# Standard deviations of the chi-square test on a segment's mean squared residual.
_Z = 3.0
# Median of the chi-square distribution with 3 degrees of freedom (rotation tangent, location).
_CHI2_3_MEDIAN = 2.365974
_MAX_ROUNDS = 40
# Where a segment of one frame still breaks the bound, the check times there (and in the
# segments beside it) weigh this much more in the next fit, at most this many times.
_BOOST, _MAX_BOOSTS = 16.0, 3


class Smoothed:
    """A smoothed track: ``spline`` (:class:`.spline_fit.HermiteSpline`), the largest departure
    ``max_departure`` from the recording at the check times (degrees for rotations, scene units
    for locations, as the model evaluates it), the ``noise`` level estimated (RMS of the
    jitter, same units) and the refinement ``rounds``."""

    def __init__(self, spline, max_departure, noise, rounds):
        self.spline, self.max_departure, self.noise, self.rounds = spline, max_departure, noise, rounds

    @property
    def knots(self):
        return self.spline.knots


def noise_level(t, y):
    """Mean squared jitter ``E‖noise‖²`` (3 degrees of freedom) of samples ``y`` (n, C) at ``t``
    (n,): the median of the normalized second divided differences, which a smooth track
    barely moves."""
    if len(t) < 3:
        return 0.0
    h1, h2 = np.diff(t)[:-1], np.diff(t)[1:]
    c = (y[2:] - y[1:-1]) / h2[:, None] - (y[1:-1] - y[:-2]) / h1[:, None]
    scale = np.sqrt(1 / h1 ** 2 + (1 / h1 + 1 / h2) ** 2 + 1 / h2 ** 2)
    return float(np.median(np.sum((c / scale[:, None]) ** 2, axis=1)) * 3.0 / _CHI2_3_MEDIAN)


def _segment_reduce(j, values, n_seg, how):
    out = np.zeros(n_seg)
    if how == "max":
        np.maximum.at(out, j, values)
        return out
    return np.bincount(j, weights=values, minlength=n_seg)


def smooth(t, y, tc, yc, bound, evaluate, departure, residual, start=START_SPACING, alpha=1e-3):
    """Refine knots among the sample times ``t`` until the fit keeps within ``bound``.

    Parameters
    ----------
    t : ndarray, shape (n,), strictly increasing sample times (the recording's frames)
    y : ndarray, shape (n, C), the samples fitted
    tc, yc : ndarray, shapes (m,), (m, C'), check times and the recording there
    bound : float, > 0, the largest departure allowed at the check times
    evaluate : callable, raw spline values (k, C) -> the track (k, C')
    departure : callable, (track (m, C'), yc) -> departure (m,) in the bound's units
    residual : callable, (track (n, C'), samples y) -> squared residual (n,) in ``noise_level``'s units
    start : int, initial knot spacing in samples

    Returns
    -------
    Smoothed
    """
    n = len(t)
    if n < 2:
        raise ValueError(f"a recording to smooth needs at least 2 frames, got {n}")
    noise = noise_level(t, y)
    idx = np.unique(np.append(np.arange(0, n, max(int(start), 1)), n - 1))
    # fitted to the recording between its frames too (the check times), so that where the knots
    # come down to one a frame the spline follows the recording's own curve between them
    alpha = alpha * len(tc) / n
    weights, boosts, best = np.ones(len(tc)), 0, None
    for rounds in range(1, _MAX_ROUNDS + 1):
        spline = fit(t[idx], tc, yc, alpha, weights)
        dev = departure(evaluate(spline(tc)), yc)
        r2 = residual(evaluate(spline(t)), y)
        n_seg = len(idx) - 1
        js, jc = spline.segment(t), spline.segment(tc)
        worst = _segment_reduce(jc, dev, n_seg, "max")
        count = np.bincount(js, minlength=n_seg).astype(float)
        mean_r2 = _segment_reduce(js, r2, n_seg, "sum") / np.maximum(count, 1.0)
        too_noisy = (count >= _NOISE_MIN_SAMPLES) & \
            (mean_r2 > noise * (1.0 + _Z * np.sqrt(2.0 / (3.0 * np.maximum(count, 1.0)))))
        split = ((worst > bound) | too_noisy) & (np.diff(idx) >= 2)
        if not split.any():
            stuck = worst > bound                # segments of one frame still off: hold them closer
            if best is None or dev.max() < best[1].max():
                best = (spline, dev)
            if not stuck.any() or boosts == _MAX_BOOSTS:
                spline, dev = best               # (the boosts can push a neighbour out: the best fit found)
                break
            near = np.convolve(stuck, np.ones(3), "same") > 0
            weights[near[jc]] *= _BOOST
            boosts += 1
            continue
        idx = np.union1d(idx, (idx[:-1][split] + idx[1:][split]) // 2)
    return Smoothed(spline, float(dev.max()) if len(dev) else 0.0, float(np.sqrt(noise)), rounds)


def smooth_rotations(t, q, tc, qc, bound_deg, start=START_SPACING):
    """Smooth recorded rotations within ``bound_deg`` degrees of the recording.

    Parameters
    ----------
    t : array_like, shape (n,), the recording's frames (strictly increasing)
    q : array_like, shape (n, 4), recorded unit quaternions (w, x, y, z) at ``t``
    tc, qc : array_like, shapes (m,), (m, 4): check times and the recording interpolated there
    bound_deg : float, > 0

    Returns
    -------
    Smoothed, with ``max_departure`` and ``noise`` in degrees (the spline's values are
    sign-continuous quaternions, not normalized: evaluate and normalize, as Blender does)
    """
    t, tc = as_times(t), as_times(tc)
    q = make_continuous(normalize(np.asarray(q, dtype=np.float64)))
    qc = make_continuous(normalize(np.asarray(qc, dtype=np.float64)))
    qc = qc * np.where(np.sum(qc[np.searchsorted(tc, t[0])] * q[0]) < 0, -1.0, 1.0)   # q's hemisphere
    bound = 1.0 - np.cos(np.radians(float(bound_deg)) / 2.0)      # in 1 − |q·p|, monotone in the angle

    def departure(track, yc):
        return 1.0 - np.abs(np.einsum("mc,mc->m", track, yc))

    def residual(track, y):                     # squared chord to the sample, sign-aligned
        s = np.sign(np.einsum("mc,mc->m", track, y))
        return np.sum((track * np.where(s == 0, 1.0, s)[:, None] - y) ** 2, axis=1)
    out = smooth(t, q, as_times(tc), qc, bound, normalize, departure, residual, start)
    out.max_departure = float(np.degrees(2.0 * np.arccos(np.clip(1.0 - out.max_departure, -1.0, 1.0))))
    out.noise = float(np.degrees(2.0 * out.noise))            # chord ≈ half the angle
    return out


def smooth_locations(t, p, tc, pc, bound, start=START_SPACING):
    """Smooth recorded locations ``p`` (n, 3) at ``t`` within ``bound`` (scene units) of the
    recording ``pc`` at the check times ``tc``. Returns :class:`Smoothed`."""
    p = np.asarray(p, dtype=np.float64)

    def departure(track, yc):
        return np.linalg.norm(track - yc, axis=1)

    def residual(track, y):
        return np.sum((track - y) ** 2, axis=1)
    return smooth(as_times(t), p, as_times(tc), np.asarray(pc, dtype=np.float64), float(bound),
                  lambda v: v, departure, residual, start)


def rms_angular_acceleration(q, t):
    """RMS angular acceleration (degrees per frame²) of orientations ``q`` (n, 4) sampled at
    ``t`` (n,), as the comparison measures it: the change of the angular velocity between
    consecutive intervals over the time between their middles. The jitter figure."""
    t = as_times(t)
    if len(t) < 3:
        return 0.0
    w = np.degrees(angular_velocity(q, t))
    mid = 0.5 * (t[1:] + t[:-1])
    acc = np.diff(w, axis=0) / np.diff(mid)[:, None]
    return float(np.sqrt((acc ** 2).sum(axis=1).mean()))
