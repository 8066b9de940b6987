"""Re-timing a flight so that it turns at constant angular speed (numpy only)."""

import numpy as np

from ._checks import as_times
from .sampling import prepare_keys, sample
from .rotation import angle_between
from .derivatives import derivative

__all__ = ["TIMINGS", "ease_profile", "ease_speed", "constant_speed_times", "constant_speed_velocity",
           "passing_times"]

TIMINGS = ("KEYED", "CONSTANT_SPEED")

# Dense samples per frame used to measure the turned angle along the curve.
_SAMPLES_PER_FRAME = 16
_MAX_SAMPLES = 4_000_000


def ease_profile(tau, ease_in=0.0, ease_out=0.0):
    """Progress ``s(τ)`` of a trapezoidal speed profile on ``[0, 1]``.

    The speed rises linearly from 0 over the first ``ease_in`` of the duration, stays
    constant, and falls to 0 over the last ``ease_out``; ``s(0) = 0``, ``s(1) = 1`` and
    ``s`` is C1. Without easing ``s(τ) = τ``.

    Parameters
    ----------
    tau : array_like, values in [0, 1]
    ease_in, ease_out : float, fractions of the duration, ``ease_in + ease_out ≤ 1``
    """
    a, b = float(ease_in), float(ease_out)
    if not (0.0 <= a <= 1.0 and 0.0 <= b <= 1.0 and a + b <= 1.0 + 1e-12):
        raise ValueError(f"ease_in ({a:g}) and ease_out ({b:g}) must be in [0, 1] and add up to at most 1")
    tau = np.clip(as_times(tau, "tau"), 0.0, 1.0)
    v = 1.0 / (1.0 - 0.5 * a - 0.5 * b)             # cruise speed, so that the area is 1
    s = np.empty_like(tau)
    rise = tau < a
    fall = tau > 1.0 - b
    mid = ~(rise | fall)
    s[rise] = 0.5 * v * tau[rise] ** 2 / a if a > 0 else 0.0
    s[mid] = v * (tau[mid] - 0.5 * a)
    r = 1.0 - tau[fall]
    s[fall] = 1.0 - (0.5 * v * r ** 2 / b if b > 0 else 0.0)
    return s


def ease_speed(tau, ease_in=0.0, ease_out=0.0):
    """``ds/dτ`` of :func:`ease_profile`: the speed profile, its area 1 over ``[0, 1]``."""
    ease_profile(np.zeros(1), ease_in, ease_out)                # validates the fractions
    a, b = float(ease_in), float(ease_out)
    tau = np.clip(as_times(tau, "tau"), 0.0, 1.0)
    v = 1.0 / (1.0 - 0.5 * a - 0.5 * b)
    out = np.full(tau.shape, v)
    if a > 0:
        out = np.where(tau < a, v * tau / a, out)
    if b > 0:
        out = np.where(tau > 1.0 - b, v * (1.0 - tau) / b, out)
    return out


def _arc_table(q, kt, method, clamp, turns=None):
    """Dense curve times and the angle turned up to each (the curve's arc length)."""
    m = int(min(_MAX_SAMPLES, max(1024, _SAMPLES_PER_FRAME * (kt[-1] - kt[0]))))
    # The key times are nodes too, so that no chord cuts a corner (SLERP's, at its keys).
    grid = np.union1d(np.linspace(kt[0], kt[-1], m), kt)
    dense = sample(q, kt, grid, method, clamp, turns)
    return grid, np.concatenate([[0.0], np.cumsum(angle_between(dense[:-1], dense[1:]))])


def constant_speed_velocity(keys, key_times, frames, method="SQUAD", ease_in=0.0, ease_out=0.0,
                            clamp=False, side="right", curve_times=None, turns=None):
    """Curve times (as :func:`constant_speed_times`) and ``dq/dt`` of the re-timed curve.

    The re-timed curve turns at ``ease_speed · total / (t1 − t0)`` radians a frame
    along the direction of the curve's own analytic ``dq/dτ``, so ``|dq/dt|`` is half
    of that (unit quaternions turn at half the rotation angle).

    ``side`` picks the one-sided direction where the curve has a corner (SLERP at its
    keys); ``curve_times`` may give the curve times already computed for ``frames``.

    Returns
    -------
    curve_times : ndarray, shape (n,)
    dq_dt : ndarray, shape (n, 4), per output frame
    """
    q, kt = prepare_keys(keys, key_times, method, turns)
    frames = as_times(frames, "frames")
    curve_t = (constant_speed_times(q, kt, frames, method, ease_in, ease_out, clamp, turns)
               if curve_times is None else np.asarray(curve_times, dtype=np.float64))
    if len(kt) < 2:
        return curve_t, np.zeros(frames.shape + (4,))
    _, arc = _arc_table(q, kt, method, clamp, turns)
    tau = np.clip((frames - kt[0]) / (kt[-1] - kt[0]), 0.0, 1.0)
    rate = 0.5 * ease_speed(tau, ease_in, ease_out) * arc[-1] / (kt[-1] - kt[0])
    d = derivative(q, kt, curve_t, method, clamp, side, turns)
    dn = np.linalg.norm(d, axis=-1, keepdims=True)
    return curve_t, np.where(dn > 0, d / np.where(dn > 0, dn, 1.0), 0.0) * rate[..., None]


def passing_times(keys, key_times, method="SQUAD", ease_in=0.0, ease_out=0.0, clamp=False, turns=None):
    """Output frames at which the re-timed flight passes its key poses, shape (K,).

    The inverse of :func:`constant_speed_times` at the key times, by interpolation on
    a dense grid of output frames (the mapping is increasing).
    """
    q, kt = prepare_keys(keys, key_times, method, turns)
    if len(kt) < 2:
        return kt.copy()
    grid = np.linspace(kt[0], kt[-1], int(min(_MAX_SAMPLES, max(1024, _SAMPLES_PER_FRAME * (kt[-1] - kt[0])))))
    curve = constant_speed_times(q, kt, grid, method, ease_in, ease_out, clamp, turns)
    out = np.interp(kt, curve, grid)
    step = grid[1] - grid[0]
    for i in range(1, len(kt) - 1):              # again on a fine grid around each estimate
        fine = np.linspace(out[i] - 2 * step, out[i] + 2 * step, 1025)
        out[i] = np.interp(kt[i], constant_speed_times(q, kt, fine, method, ease_in, ease_out, clamp, turns), fine)
    out[0], out[-1] = kt[0], kt[-1]
    return out


def constant_speed_times(keys, key_times, frames, method="SQUAD", ease_in=0.0, ease_out=0.0, clamp=False,
                         turns=None):
    """Curve times at which to sample so the flight turns at constant angular speed.

    The curve through the keys (``method``) is measured densely; the angle turned
    so far is inverted so that output frame ``f`` reaches the fraction
    ``ease_profile((f − t0)/(t1 − t0))`` of the whole turn, over the same total
    duration ``[t0, t1]`` as the keys. Key poses are passed at other frames than
    their keyed ones, which is the point. A flight that does not turn keeps its timing.

    Parameters
    ----------
    keys, key_times : as for :func:`addon.core.sample`
    frames : array_like, shape (n,), output frames
    method : str
    clamp : bool, SQUAD's overshoot limits (see :func:`addon.core.sample`)

    Returns
    -------
    ndarray, shape (n,), curve times in ``[t0, t1]`` to pass to ``sample`` (and to the
    location path, so position stays in step with orientation)
    """
    q, kt = prepare_keys(keys, key_times, method, turns)
    frames = as_times(frames, "frames")
    t0, t1 = kt[0], kt[-1]
    if len(kt) < 2:
        return np.full(frames.shape, t0)
    grid, arc = _arc_table(q, kt, method, clamp, turns)
    total = arc[-1]
    tau = np.clip((frames - t0) / (t1 - t0), 0.0, 1.0)
    progress = ease_profile(tau, ease_in, ease_out)
    if total <= 1e-12:
        return t0 + progress * (t1 - t0)
    return np.interp(progress * total, arc, grid)
