"""Re-timing a flight so that it turns at constant angular speed: the functional forms of
:class:`addon.core.flight.Flight`'s Constant Speed methods (numpy only).

Each call builds one Flight; code that asks more than once (a bake) builds the Flight itself
and calls its methods, so its tables are built once.
"""

import numpy as np

from .ease import ease_profile, ease_speed
from .flight import TIMINGS, Flight

__all__ = ["TIMINGS", "ease_profile", "ease_speed", "constant_speed_times", "constant_speed_velocity",
           "passing_times"]


def _retimed(keys, key_times, method, ease_in, ease_out, clamp, turns):
    return Flight(keys, key_times, method, clamp, turns, "CONSTANT_SPEED", ease_in, ease_out)


def constant_speed_velocity(keys, key_times, frames, method="SQUAD", ease_in=0.0, ease_out=0.0,
                            clamp=False, side="right", curve_times=None, turns=None):
    """Curve times (as :func:`constant_speed_times`) and ``dq/dt`` of the re-timed curve
    (:meth:`Flight.velocity <addon.core.flight.Flight.velocity>`).

    Returns
    -------
    curve_times : ndarray, shape (n,)
    dq_dt : ndarray, shape (n, 4), per output frame
    """
    flight = _retimed(keys, key_times, method, ease_in, ease_out, clamp, turns)
    curve_t = flight.curve_times(frames) if curve_times is None else np.asarray(curve_times, dtype=np.float64)
    return curve_t, flight.velocity(frames, side, curve_t)


def passing_times(keys, key_times, method="SQUAD", ease_in=0.0, ease_out=0.0, clamp=False, turns=None):
    """Output frames at which the re-timed flight passes its key poses, shape (K,)
    (:meth:`Flight.passing_times <addon.core.flight.Flight.passing_times>`)."""
    return _retimed(keys, key_times, method, ease_in, ease_out, clamp, turns).passing_times()


def constant_speed_times(keys, key_times, frames, method="SQUAD", ease_in=0.0, ease_out=0.0, clamp=False,
                         turns=None):
    """Curve times at which to sample so the flight turns at constant angular speed
    (:meth:`Flight.curve_times <addon.core.flight.Flight.curve_times>`).

    The curve through the keys (``method``) is measured densely; the angle turned so far is
    inverted so that output frame ``f`` reaches the fraction ``ease_profile((f − t0)/(t1 − t0))``
    of the whole turn, over the same total duration ``[t0, t1]`` as the keys. Key poses are
    passed at other frames than their keyed ones, which is the point. A flight that does not
    turn keeps its timing.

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
    return _retimed(keys, key_times, method, ease_in, ease_out, clamp, turns).curve_times(frames)
