"""The rotation part of a bake: exact curve → Bezier keys → F-curves → measured error.

Keys are Bezier with handles a third of the neighbouring interval along the exact
``dq/dt`` (one-sided at the ends), so Blender's own per-channel cubic, normalized,
follows the curve between keys: ALIGNED where the curve is C1 (SQUAD everywhere,
SLERP inside its arcs), FREE where its velocity jumps (SLERP at its key poses).
Tolerance 0 keys every sample; above 0 the fewest key frames shared by the four
channels that keep Blender's evaluation within the tolerance at every check time
(:data:`CHECK_PER_FRAME` a frame), the key poses always among them
(:mod:`addon.core.bezier_fit`). The error reported is measured afterwards from the
written F-curves with Blender's own ``fcurve.evaluate`` on that check grid.
"""

import time

import numpy as np

from .. import core
from ..core.bezier_fit import ExactCurve, fit_keys
from ..core.hermite import bezier_keys
from ..core.timing import constant_speed_times, constant_speed_velocity
from . import fcurves

__all__ = ["CHECK_PER_FRAME", "RotationKeys", "exact_curve", "plan_keys", "write_keys",
           "measure_error_deg", "bake_rotation"]

# Check times per frame at which a bake is held to its tolerance and measured.
CHECK_PER_FRAME = 8
# Margin kept below the tolerance by the fit (float32 rounding and Blender's own solve).
_MARGIN = 0.98
_PATH = "rotation_quaternion"


class RotationKeys:
    """What is written: ``keys`` (:class:`addon.core.hermite.BezierKeys`), ``aligned`` (k,)
    bool, the check times ``tc`` (m,) with exact values ``qc`` (m, 4), and timings."""

    def __init__(self, keys, aligned, tc, qc, seconds):
        self.keys, self.aligned, self.tc, self.qc, self.seconds = keys, aligned, tc, qc, seconds
        self.count = len(keys.x)


def _exact(quats, frames, times, request):
    """Exact values, left and right slopes (per frame) at ``times``, and the corners mask."""
    method, clamp = request.method, request.clamp
    if request.timing == "CONSTANT_SPEED" and len(frames) > 1:
        curve_t, d = constant_speed_velocity(quats, frames, times, method, request.ease_in,
                                             request.ease_out, clamp)
        return core.sample(quats, frames, curve_t, method, clamp), d, d, np.zeros(len(times), bool)
    q = core.sample(quats, frames, times, method, clamp)
    right = core.derivative(quats, frames, times, method, clamp, side="right")
    left = core.derivative(quats, frames, times, method, clamp, side="left")
    corners = np.zeros(len(times), bool)
    if method == "SLERP" and len(frames) > 2:
        corners = np.isin(times, frames[1:-1])
    return q, left, right, corners


def _exact_values(quats, frames, times, request):
    if request.timing == "CONSTANT_SPEED" and len(frames) > 1:
        times = constant_speed_times(quats, frames, times, request.method, request.ease_in,
                                     request.ease_out, request.clamp)
    return core.sample(quats, frames, times, request.method, request.clamp)


def exact_curve(quats, frames, t, request):
    """The exact curve at the sample times ``t`` and on the check grid: :class:`ExactCurve`."""
    q, left, right, corners = _exact(quats, frames, t, request)
    tc = np.union1d(core.sample_grid(frames, CHECK_PER_FRAME), t)
    qc = _exact_values(quats, frames, tc, request)
    curve = ExactCurve(t, q, left, right, tc, qc)
    curve.corners = corners
    return curve


def plan_keys(quats, frames, t, request):
    """Choose and shape the rotation keys (no bpy calls): a :class:`RotationKeys`."""
    t0 = time.perf_counter()
    curve = exact_curve(quats, frames, t, request)
    n = len(t)
    if request.tolerance_deg > 0 and n > 2:
        keyed = np.searchsorted(t, frames) if request.timing == "KEYED" else ()
        tol = _MARGIN * request.tolerance_deg - 1e-5
        keep, lam_l, lam_r = fit_keys(curve, tol, keyed)
    else:
        keep, lam_l, lam_r = np.arange(n), 1.0, 1.0
    keys = bezier_keys(t[keep], curve.q[keep], curve.left[keep], curve.right[keep], lam_l, lam_r)
    return RotationKeys(keys, ~curve.corners[keep], curve.tc, curve.qc, time.perf_counter() - t0)


def write_keys(obj, plan):
    """Write the planned keys into ``obj``'s rotation_quaternion F-curves."""
    fcurves.write_bezier_keys(obj, _PATH, plan.keys, plan.aligned)


def measure_error_deg(obj, tc, qc):
    """Largest angle (degrees) between what ``obj``'s written rotation F-curves give at
    ``tc`` (Blender's ``fcurve.evaluate``, normalized as Blender does) and ``qc``."""
    curves = {fc.array_index: fc for fc in fcurves.object_fcurves(obj) if fc.data_path == _PATH}
    held = np.empty((len(tc), 4))
    frames = tc.tolist()
    for i in range(4):
        held[:, i] = list(map(curves[i].evaluate, frames))
    return float(np.degrees(core.angle_between(held, qc).max()))


def bake_rotation(obj, quats, frames, t, request):
    """Plan, write and measure the rotation keys. Returns ``(plan, max_error_deg)``."""
    plan = plan_keys(quats, frames, t, request)
    write_keys(obj, plan)
    return plan, measure_error_deg(obj, plan.tc, plan.qc)
