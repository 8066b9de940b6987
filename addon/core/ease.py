"""Easing of a re-timed flight: the trapezoidal speed profile and its progress (numpy only)."""

import numpy as np

from ._checks import as_times

__all__ = ["check_ease", "ease_profile", "ease_speed", "progress", "speed"]


def check_ease(ease_in=0.0, ease_out=0.0):
    """``(ease_in, ease_out)`` as floats if both are in [0, 1] and add up to at most 1, else ``ValueError``."""
    a, b = float(ease_in), float(ease_out)
    if not (0.0 <= a <= 1.0 and 0.0 <= b <= 1.0 and a + b <= 1.0 + 1e-12):
        raise ValueError(f"ease_in ({a:g}) and ease_out ({b:g}) must be in [0, 1] and add up to at most 1")
    return a, b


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
    return progress(np.clip(as_times(tau, "tau"), 0.0, 1.0), *check_ease(ease_in, ease_out))


def progress(tau, a, b):
    """:func:`ease_profile` of ``tau`` (ndarray in [0, 1]) with fractions ``a``, ``b`` already
    checked (:func:`check_ease`), as a :class:`~addon.core.flight.Flight` holds them."""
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
    return speed(np.clip(as_times(tau, "tau"), 0.0, 1.0), *check_ease(ease_in, ease_out))


def speed(tau, a, b):
    """:func:`ease_speed` of ``tau`` (ndarray in [0, 1]) with checked fractions ``a``, ``b``."""
    v = 1.0 / (1.0 - 0.5 * a - 0.5 * b)
    out = np.full(tau.shape, v)
    if a > 0:
        out = np.where(tau < a, v * tau / a, out)
    if b > 0:
        out = np.where(tau > 1.0 - b, v * (1.0 - tau) / b, out)
    return out
