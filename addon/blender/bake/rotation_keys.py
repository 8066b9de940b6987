"""The rotation part of a bake: exact curve → Bezier keys → F-curves → measured error.

Keys are Bezier with handles a third of the neighbouring interval along the exact
``dq/dt`` (one-sided at the ends), so Blender's own per-channel cubic, normalized,
follows the curve between keys: ALIGNED where the curve is C1 (SQUAD everywhere,
SLERP inside its arcs), FREE where its velocity jumps (SLERP at its key poses).
Tolerance 0 keys every sample; above 0 the fewest key frames shared by the four
channels that keep Blender's evaluation within the tolerance at every check time
(:data:`CHECK_PER_FRAME` a frame), the key poses always among them
(:mod:`addon.core.bezier_fit`). The error reported is measured afterwards from the
written F-curves, read back as stored and evaluated as ``fcurve.evaluate`` does (bit for bit,
in bulk: :func:`..animation.curves.evaluate_bulk`), on that check grid.
"""

import time

import numpy as np

from ... import core
from ...core.bezier_fit import ExactCurve, fit_keys
from ...core.grid import sorted_union
from ...core.hermite import bezier_keys
from ..animation.actions import find_fcurves
from ..animation.curves import evaluate_bulk, evaluate_sets, written_keys
from ..animation.keyframes import INTERPOLATION_VALUES, write_bezier_keys

__all__ = ["CHECK_PER_FRAME", "check_per_frame", "RotationKeys", "check_values", "exact_curve",
           "plan_keys", "write_keys", "measure_error_deg", "measure_errors_deg", "held_values",
           "bake_rotation"]

# Check times per frame at which a bake is held to its tolerance and measured (a power
# of two, so that Blender's bulk sampling is exact; more where subframes ask for it).
CHECK_PER_FRAME = 8


def check_per_frame(subframes):
    """Check times per frame for a bake at ``subframes`` samples a frame: a power of two, ≥ 8."""
    return max(CHECK_PER_FRAME, 1 << (max(int(subframes), 1) - 1).bit_length())
# Candidates measured exactly after the cheap ranking of the error (ties in float64 |cos|).
_WORST = 32
# A sparse fit keeps within the tolerance less what float32 key values and frames can move
# Blender's curve (:func:`_float32_slack_deg`), never within less than half the tolerance; where Blender's
# measured evaluation of the keys is still above the tolerance, a second fit keeps within twice
# that excess less (down to a quarter of the tolerance), and the closer of the two is kept.
_FIRST, _FLOOR = 0.5, 0.25
_PATH = "rotation_quaternion"
# Samples closer than this to a key pose or corner give way to it: Blender merges keys
# less than 0.01 frames apart (BEZT_BINARYSEARCH_THRESH, in fcurve.update()).
_SAME_FRAME = 0.02


class RotationKeys:
    """What is written: ``keys`` (:class:`addon.core.hermite.BezierKeys`), ``aligned`` (k,)
    bool, the check times ``tc`` (m,) with exact values ``qc`` (m, 4), and timings."""

    def __init__(self, keys, aligned, tc, qc, seconds, fitted=False, every_sample=False):
        self.keys, self.aligned, self.tc, self.qc, self.seconds = keys, aligned, tc, qc, seconds
        self.count = len(keys.x)
        self.fitted = fitted               # chosen by the sparse fit (a tighter fit may choose others)
        self.every_sample = every_sample   # every candidate keyed: only more Subframes bring it closer


def _separate(t, anchors):
    """``t`` without the samples closer than :data:`_SAME_FRAME` to one of ``anchors`` (which
    are added): ``fcurve.update`` merges keys less than 0.01 frames apart."""
    if len(anchors) == 0:
        return t
    i = np.clip(np.searchsorted(anchors, t), 1, len(anchors)) - 1
    gap = np.minimum(np.abs(t - anchors[i]), np.abs(t - anchors[np.minimum(i + 1, len(anchors) - 1)]))
    return np.union1d(t[(gap >= _SAME_FRAME) | np.isin(t, anchors)], anchors)


def _key_times(flight, t):
    """The rotation key candidates: the samples, kept apart from the key poses (Keyed) or,
    for SLERP re-timed to constant speed, with the frames where the flight passes its
    inner key poses (its corners) added, to be keys with FREE handles."""
    if flight.timing != "CONSTANT_SPEED":
        return _separate(t, flight.key_times)
    return _separate(t, flight.corners()) if len(flight.corners()) else t


def _exact(flight, times):
    """Exact values, left and right slopes (per frame) at ``times``, and the corners mask."""
    corners = np.zeros(len(times), bool)
    kt, at = flight.key_times, flight.corners()
    if flight.retimed:
        curve_t = flight.curve_times(times)
        if len(at):                          # SLERP passes its inner key poses at corners: exactly there
            corners = np.isin(times, at)
            curve_t[corners] = kt[1:-1][np.searchsorted(at, times[corners])]
        right = flight.velocity(times, "right", curve_t)
        left = flight.velocity(times, "left", curve_t) if len(at) else right
        return flight.curve(curve_t), left, right, corners
    q, right = flight.curve_with_derivative(times, "right")
    left = right
    if len(at):
        # SQUAD is C1; SLERP's velocity jumps at its inner key poses, and only there.
        corners = np.isin(times, at)
        left = right.copy()
        left[corners] = flight.curve_with_derivative(times[corners], "left")[1]
    return q, left, right, corners


def check_values(flight, t, subframes):
    """The check grid (:func:`check_per_frame` a frame at ``subframes`` samples a frame, the
    samples ``t`` and the key times) and ``flight`` there: ``(tc (m,), qc (m, 4))``."""
    tc = sorted_union(core.sample_grid(flight.key_times, check_per_frame(subframes)), t)
    return tc, flight.sample(tc)


def exact_curve(flight, t, subframes):
    """``flight`` (:class:`addon.core.flight.Flight`) at the sample times ``t`` and on the check
    grid: :class:`ExactCurve`."""
    q, left, right, corners = _exact(flight, t)
    curve = ExactCurve(t, q, left, right, *check_values(flight, t, subframes))
    curve.corners = corners
    return curve


def plan_keys(flight, t, request, less_deg=0.0):
    """Choose and shape the rotation keys of ``flight`` (no bpy calls): a :class:`RotationKeys`.

    ``request`` gives the tolerance and subframes. A dense plan (tolerance 0) needs no check
    grid; its ``tc``, ``qc`` are None until :func:`bake_rotation` measures it. A sparse one keeps
    within the tolerance less the float32 slack (at least half the tolerance), less
    ``less_deg`` (at least a quarter).
    """
    t0 = time.perf_counter()
    t = _key_times(flight, t)
    n = len(t)
    if request.tolerance_deg > 0 and n > 2:
        curve = exact_curve(flight, t, request.subframes)
        q, left, right, corners, tc, qc = (curve.q, curve.left, curve.right, curve.corners,
                                           curve.tc, curve.qc)
        keyed = np.searchsorted(t, flight.key_times) if flight.timing == "KEYED" else np.flatnonzero(corners)
        if len(np.unique(keyed)) >= n:       # a key pose at every candidate (a recording): none can go
            keys = bezier_keys(t, q, left, right, 1.0, 1.0)
            return RotationKeys(keys, ~corners, tc, qc, time.perf_counter() - t0, every_sample=True)
        tol = max(request.tolerance_deg - _float32_slack_deg(curve), _FIRST * request.tolerance_deg) - less_deg
        keep, lam_l, lam_r = fit_keys(curve, max(tol, _FLOOR * request.tolerance_deg), keyed)
    else:
        q, left, right, corners = _exact(flight, t)
        tc = qc = None
        keep, lam_l, lam_r = slice(None), 1.0, 1.0
    keys = bezier_keys(t[keep], q[keep], left[keep], right[keep], lam_l, lam_r)
    return RotationKeys(keys, ~corners[keep], tc, qc, time.perf_counter() - t0, fitted=tc is not None,
                        every_sample=tc is None)


def _float32_slack_deg(curve):
    """How far (degrees) float32 storage can move Blender's curve off the fit's float64 model:
    the key values' rounding, and the frames' (a handle frame off by half a float32 step at
    the frame farthest from 0 shifts Blender's solved parameter) at the curve's top speed; doubled."""
    speed_deg = np.degrees(2.0 * np.sqrt(np.einsum("ij,ij->i", curve.right, curve.right)).max())
    step = float(np.spacing(np.float32(np.abs(curve.t).max())))
    return 1e-5 + 2.0 * speed_deg * step


def write_keys(target, plan):
    """Write the planned keys into ``target``'s rotation_quaternion F-curves."""
    write_bezier_keys(target.id, target.path(_PATH), plan.keys, plan.aligned, target.group)


def measure_error_deg(target, plan):
    """Largest angle (degrees) between what ``target``'s rotation F-curves, just written from
    ``plan`` (:class:`RotationKeys`), give at ``plan.tc`` (Blender's own evaluation, normalized as
    Blender does) and ``plan.qc``."""
    return measure_errors_deg([(target, plan)])[0]


def measure_errors_deg(measures):
    """:func:`measure_error_deg` of each ``(target, plan)`` of ``measures``: the curves of targets
    at the same check times (the bones of one bake) evaluated together. What Blender stores is
    read back where ``fcurve.update()`` may have changed it (:func:`..animation.curves.written_keys`)."""
    curves = [_curves(target, _PATH, 4) for target, _ in measures]
    keys = [[written_keys(fc, plan.keys.x, plan.keys.y[:, i], np.full(plan.count, INTERPOLATION_VALUES["BEZIER"]))
             for i, fc in enumerate(fcs)] for fcs, (_, plan) in zip(curves, measures)]
    held = evaluate_sets(curves, [plan.tc for _, plan in measures], keys)
    return [_largest_angle_deg(h, plan.qc) for h, (_, plan) in zip(held, measures)]


def _largest_angle_deg(held, qc):
    # The farthest samples by |cos| of the half angle (cheap), then their angles exactly (atan2).
    closeness = np.abs(np.einsum("ij,ij->i", held, qc)) / np.sqrt(np.einsum("ij,ij->i", held, held))
    worst = _least(closeness)
    return float(np.degrees(core.angle_between(held[worst], qc[worst]).max()))


def _least(values, block=256):
    """Indices of the ``_WORST + 1`` least of ``values`` (as ``argpartition``): found among the
    blocks of ``block`` values with the least minima (a full ``argpartition`` of 80,000 costs 1.5 ms)."""
    k = min(_WORST, len(values) - 1)
    if len(values) <= 8 * block * (k + 1):
        return np.argpartition(values, k)[:k + 1]
    whole = len(values) // block * block
    lows = np.append(np.fmin.reduce(values[:whole].reshape(-1, block), axis=1),    # NaN-blind, as argpartition
                     np.fmin.reduce(values[whole:], initial=np.inf))
    first = np.argpartition(lows, k)[:k + 1] * block
    pool = (first[:, None] + np.arange(block)).ravel()
    pool = pool[pool < len(values)]
    return pool[np.argpartition(values[pool], k)[:k + 1]]


def _curves(target, path, width):
    found = find_fcurves(target.action, target.slot_identifier(), target.path(path), width)
    if found is None:
        by_index = {fc.array_index: fc for fc in target.own(target.curves(), path)}
        found = [by_index[i] for i in range(width)]
    return found


def held_values(target, path, width, tc):
    """What ``target``'s written F-curves of ``path`` (``width`` channels) hold at ``tc`` (m,):
    (m, width), Blender's own evaluation, not normalized.

    The curves are read back as Blender stores them and evaluated by
    :func:`..animation.curves.evaluate_bulk`: bit for bit ``fcurve.evaluate``, in bulk, one
    parameter solve for the channels.
    """
    return evaluate_bulk(_curves(target, path, width), tc)


def bake_rotation(target, flight, t, request, measure=True):
    """Plan, write and measure the rotation keys of ``flight`` (:class:`addon.core.flight.Flight`)
    at the samples ``t``, within ``request``'s tolerance. Returns ``(plan, max_error_deg)``.

    Sparse keys are fitted within the tolerance less the float32 slack; where Blender's
    evaluation of the written keys is still above the tolerance, they are fitted once more
    within twice the excess less, and the closer fit is kept (its error may still be above the
    tolerance, far from frame 0, where float32 frames are coarse: the caller says so). Dense
    keys with ``measure`` False are left to measure (error None; :func:`measure_errors_deg` of
    ``(target, plan)``), as a batch of bones does, together.
    """
    plan = plan_keys(flight, t, request)
    write_keys(target, plan)
    if plan.tc is None:
        plan.tc, plan.qc = check_values(flight, t, request.subframes)
    if not measure and (request.tolerance_deg <= 0 or plan.every_sample):
        return plan, None                          # measured with the other bones (every sample keyed)
    error = measure_error_deg(target, plan)
    if not plan.fitted or error <= request.tolerance_deg:     # every sample keyed: nothing to fit tighter
        return plan, error
    again = plan_keys(flight, t, request, 2.0 * (error - request.tolerance_deg))
    write_keys(target, again)
    second = measure_error_deg(target, again)
    if second <= error:
        return again, second
    write_keys(target, plan)                       # the first was closer
    return plan, error
