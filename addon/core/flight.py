"""The flight: key poses, their interpolation and timing, validated and prepared once (numpy only).

As scipy's ``RotationSpline``, a :class:`Flight` is a value: the constructor checks the keys,
key times, turns, method, clamp, timing and easing once, makes the keys sign-continuous and
winds them along the turns, and builds each segment's tracks; its methods then evaluate it at
any times, vectorized. The arc-length table a re-timed flight needs is built once, the first
time it is needed, and kept. Bake, the sparse fit, smoothing, twins and metrics all take one.

Two clocks: *curve times* are the keys' own timing (key ``i`` at ``key_times[i]``);
*frames* are the output's. With Keyed timing they are the same; with Constant Speed a frame
``f`` is the curve time where the flight has turned the fraction ``ease_profile((f − t0)/(t1 −
t0))`` of its whole turn, so it turns at one steady angular speed over the same duration
(:mod:`addon.core.ease`), passing its key poses at other frames (:meth:`Flight.passing_times`).
"""

import copy

import numpy as np

from ._checks import as_times
from .derivatives import check_side, evaluate_with_derivative, rate_of_turn
from . import ease
from .rotation import angle_between
from .sampling import evaluate, prepare_segments, segment_tracks
from .turns import segment_detours

__all__ = ["Flight", "TIMINGS"]

TIMINGS = ("KEYED", "CONSTANT_SPEED")

# Dense samples per frame used to measure the turned angle along the curve (its arc length).
_SAMPLES_PER_FRAME = 16
_MAX_SAMPLES = 4_000_000
# Output frames around each estimate at which a re-timed flight's key passing is found again.
_FINE = 1025


def _arc_grid_size(kt):
    return int(min(_MAX_SAMPLES, max(1024, _SAMPLES_PER_FRAME * (kt[-1] - kt[0]))))


class Flight:
    """A keyed rotation flight through ``keys`` at ``key_times``.

    Parameters
    ----------
    keys : array_like, shape (K, 4)
        Key rotations ``(w, x, y, z)``, finite, none of zero norm; normalized and made
        sign-continuous here (negating any key leaves every result unchanged).
    key_times : array_like, shape (K,)
        Finite, strictly increasing, in frames.
    method : {'SQUAD', 'SLERP'}
        ``'SLERP'``: great-circle segments at constant angular speed (C0 at the keys);
        ``'SQUAD'``: Shoemake's C1 spherical cubic (:mod:`addon.core.squad`).
    clamp : bool, default False
        SQUAD only: tangents limited so the curve never overshoots a key.
    turns : array_like, shape (K−1, 3), optional
        Each segment's measured turn (rotation vector, radians, in its start key's axes);
        segments past half a turn follow it (:mod:`addon.core.turns`).
    timing : {'KEYED', 'CONSTANT_SPEED'}
    ease_in, ease_out : float
        Constant Speed: fractions of the flight spent speeding up and slowing down.

    Raises ``ValueError`` naming the argument (and the first bad index) before anything
    is computed. One key is a constant hold.

    Attributes
    ----------
    keys : ndarray, shape (K, 4), unit, sign-continuous, wound along the turns
    key_times : ndarray, shape (K,)
    turns : ndarray, shape (K−1, 3), or None
    method, clamp, timing, ease_in, ease_out : as given, checked
    """

    def __init__(self, keys, key_times, method="SQUAD", clamp=False, turns=None, timing="KEYED",
                 ease_in=0.0, ease_out=0.0):
        q, kt, L, long = prepare_segments(keys, key_times, method, turns)
        if timing not in TIMINGS:
            raise ValueError(f"unknown timing {timing!r}: use one of {', '.join(TIMINGS)}")
        self.ease_in, self.ease_out = ease.check_ease(ease_in, ease_out)
        self.keys, self.key_times = q, kt
        self.turns = None if turns is None else np.asarray(turns, dtype=np.float64)   # checked above
        self.method, self.clamp, self.timing = method, bool(clamp), timing
        self._logs, self._long = L, long
        self._tracks = segment_tracks(q, kt, L, long, method, self.clamp) if len(q) > 1 else None
        self._curve_tables = {}              # the arc table, on first need; shared by with_timing's flights
        self._passing = None

    # -- the curve, on its own timing ------------------------------------------------------------

    @property
    def retimed(self):
        """True where frames and curve times differ (Constant Speed with two keys or more)."""
        return self.timing == "CONSTANT_SPEED" and len(self.key_times) > 1

    def curve(self, times):
        """The curve at curve ``times`` (any shape): shape ``times.shape + (4,)``, unit,
        sign-continuous along sorted times; holds the end keys outside the key range; F-contiguous
        component-major (``out[:, k]`` contiguous, as per-channel F-curve writes want)."""
        return evaluate(self.keys, self.key_times, self._tracks, self.method, times)

    def curve_with_derivative(self, times, side="right"):
        """The curve and ``dq/dt`` (per curve frame) at curve ``times``: two arrays ``times.shape + (4,)``.

        ``side`` picks the one-sided derivative at interior key times (:mod:`addon.core.derivatives`)."""
        return evaluate_with_derivative(self.keys, self.key_times, self._tracks, self.method, times,
                                        check_side(side))

    def arc_table(self):
        """Dense curve times and the angle (radians) turned up to each: ``(grid (m,), arc (m,))``.

        Built once (the key times are nodes too, so no chord cuts SLERP's corners)."""
        tables = self._curve_tables
        if "arc" not in tables:
            kt = self.key_times
            grid = np.union1d(np.linspace(kt[0], kt[-1], _arc_grid_size(kt)), kt)
            dense = self.curve(grid)
            tables["arc"] = grid, np.concatenate([[0.0], np.cumsum(angle_between(dense[:-1], dense[1:]))])
        return tables["arc"]

    # -- the flight, on the output's frames --------------------------------------------------------

    def curve_times(self, frames):
        """The curve times the flight is at on output ``frames``: shape (n,) as ``frames``.

        Keyed: the frames themselves. Constant Speed: where the turned angle reaches the eased
        fraction of the whole turn (a flight that does not turn keeps its timing)."""
        frames = as_times(frames, "frames")
        kt = self.key_times
        if not self.retimed:
            return np.full(frames.shape, kt[0]) if len(kt) < 2 and self.timing != "KEYED" else frames.copy()
        t0, t1 = kt[0], kt[-1]
        grid, arc = self.arc_table()
        progress = ease.progress(np.clip((frames - t0) / (t1 - t0), 0.0, 1.0), self.ease_in, self.ease_out)
        if arc[-1] <= 1e-12:
            return t0 + progress * (t1 - t0)
        return np.interp(progress * arc[-1], arc, grid)

    def sample(self, frames):
        """Orientations at output ``frames`` (any shape): ``frames.shape + (4,)`` (as :meth:`curve`)."""
        return self.curve(self.curve_times(frames) if self.retimed else frames)

    def velocity(self, frames, side="right", curve_times=None):
        """``dq/dt`` per output frame at ``frames`` (n,): shape (n, 4).

        Constant Speed: along the curve's own analytic direction, at ``ease_speed · total /
        (t1 − t0)`` radians a frame (``|dq/dt|`` half of it). ``curve_times``: those of
        ``frames`` if already computed (:meth:`curve_times`), e.g. with corners snapped to keys."""
        frames = as_times(frames, "frames")
        if not self.retimed:
            return self.curve_with_derivative(frames, side)[1]
        curve_t = self.curve_times(frames) if curve_times is None else np.asarray(curve_times, np.float64)
        kt = self.key_times
        tau = np.clip((frames - kt[0]) / (kt[-1] - kt[0]), 0.0, 1.0)
        rate = 0.5 * ease.speed(tau, self.ease_in, self.ease_out) * self.arc_table()[1][-1] / (kt[-1] - kt[0])
        d = self.curve_with_derivative(curve_t, side)[1]
        dn = np.linalg.norm(d, axis=-1, keepdims=True)
        return np.where(dn > 0, d / np.where(dn > 0, dn, 1.0), 0.0) * rate[..., None]

    def sample_with_velocity(self, frames, side="right"):
        """:meth:`sample` and :meth:`velocity` at ``frames`` in one pass: ``(q, dq/dt)``, each (n, 4)."""
        if not self.retimed:
            return self.curve_with_derivative(frames, side)
        curve_t = self.curve_times(frames)
        return self.curve(curve_t), self.velocity(frames, side, curve_t)

    def angular_velocity(self, frames, side="right", body=False):
        """Angular velocity (rad per output frame) at ``frames``: shape ``frames.shape + (3,)``, world
        axes (``body=True``: the rotating target's own)."""
        return rate_of_turn(self.sample(frames), self.velocity(frames, side), body)

    def passing_times(self):
        """Output frames at which the flight passes its key poses, shape (K,) (Keyed: the key times).

        Constant Speed: the inverse of :meth:`curve_times` at the key times, on a dense grid of
        frames and again on a fine one around each estimate. Computed once."""
        if self._passing is None:
            kt = self.key_times
            out = kt.copy()
            if self.retimed:
                grid = np.linspace(kt[0], kt[-1], _arc_grid_size(kt))
                out = np.interp(kt, self.curve_times(grid), grid)
                if len(kt) > 2:
                    step = grid[1] - grid[0]
                    fine = out[1:-1, None] + np.linspace(-2 * step, 2 * step, _FINE)
                    curve = self.curve_times(fine.ravel()).reshape(fine.shape)
                    out[1:-1] = [np.interp(k, c, f) for k, c, f in zip(kt[1:-1], curve, fine)]
                out[0], out[-1] = kt[0], kt[-1]
            self._passing = out
        return self._passing.copy()

    def corners(self):
        """Output frames where the flight's velocity jumps: SLERP's inner key poses (passed there), (c,)."""
        if self.method != "SLERP" or len(self.key_times) < 3:
            return np.empty(0)
        return self.passing_times()[1:-1]

    def detours(self, curve, times):
        """The segments past half a turn that a sampled ``curve`` (n, 4) at sorted curve ``times`` (n,)
        travels more than half a turn more or less than their turn: a list of ``(i, travelled,
        turned)`` (:func:`addon.core.turns.long_turn_detours`)."""
        return segment_detours(curve, times, self.key_times, self._logs, self._long)

    def with_timing(self, timing, ease_in=0.0, ease_out=0.0):
        """The same curve on another timing: a new Flight sharing this one's tracks and arc table."""
        if timing not in TIMINGS:
            raise ValueError(f"unknown timing {timing!r}: use one of {', '.join(TIMINGS)}")
        other = copy.copy(self)
        other.timing, (other.ease_in, other.ease_out) = timing, ease.check_ease(ease_in, ease_out)
        other._passing = None
        return other

    def __repr__(self):
        return (f"Flight({len(self.key_times)} keys, {self.method}{' clamped' if self.clamp else ''}, "
                f"{self.timing.lower()}, frames {self.key_times[0]:g}..{self.key_times[-1]:g})")
