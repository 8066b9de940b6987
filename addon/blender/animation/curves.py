"""Reading F-curves: key values, Blender's own evaluation at any times, keyed rotations.

Read-only companion of :mod:`.keyframes`: the values Blender's own interpolation
gives, read in bulk where it can be.
"""

import numpy as np

from ... import core
from ...core import fcurve_eval
from ...problems import Refused, refusal
from .actions import rotation_path
from .keyframes import INTERPOLATION_VALUES

# Blender's interpolation enum values the numpy evaluator models (CONSTANT, LINEAR, BEZIER)
_NUMPY_IPO = [INTERPOLATION_VALUES[name] for name in fcurve_eval.INTERPOLATIONS]

__all__ = ["read_keys", "curve_keys", "written_keys", "evaluate_bulk", "evaluate_sets", "evaluate_curves", "evaluate_channel",
           "rotations_to_quaternions", "keyed_rotations"]


def read_keys(target, prop, length):
    """Key values of ``target``'s channel ``prop`` [0..length) in bulk: array (n_keys, length)."""
    found = {fc.array_index: fc for fc in target.own(target.curves(), prop)}
    n = len(found[0].keyframe_points)
    buf = np.empty(2 * n, dtype=np.float32)
    out = np.empty((n, length))
    for i in range(length):
        found[i].keyframe_points.foreach_get("co", buf)
        out[:, i] = buf[1::2]
    return out


def curve_keys(fc):
    """``fc``'s keys as :class:`addon.core.fcurve_eval.CurveKeys` (read in bulk), or None where the
    numpy evaluator does not model the curve: F-curve modifiers, easing interpolations, no keys."""
    kp = fc.keyframe_points
    n = len(kp)
    if n == 0 or len(fc.modifiers) or fc.extrapolation not in fcurve_eval.EXTRAPOLATIONS:
        return None
    ipo = np.empty(n, dtype=np.int32)
    kp.foreach_get("interpolation", ipo)
    if not np.isin(ipo, _NUMPY_IPO).all():
        return None
    co, hl, hr = (np.empty(2 * n, dtype=np.float32) for _ in range(3))
    kp.foreach_get("co", co)
    kp.foreach_get("handle_left", hl)
    kp.foreach_get("handle_right", hr)
    return fcurve_eval.CurveKeys.from_flat(co, hl, hr, ipo, fc.extrapolation)


def written_keys(fc, x, y, interpolation):
    """:func:`curve_keys` of ``fc`` just written with key frames ``x``, values ``y`` (n,) and
    ``interpolation`` (n,) ints: the handles read back (``fcurve.update()`` realigns them), the
    rest as written, rounded to float32 as Blender stores them. ``update()`` leaves those alone
    while the keys are sorted and none is merged (it merges keys less than 0.01 frames apart), so
    where the key count or order is not as written, the whole curve is read back."""
    kp = fc.keyframe_points
    x = np.asarray(x, dtype=np.float32)
    if len(kp) != len(x) or not (x[1:] > x[:-1]).all() or len(fc.modifiers) \
            or fc.extrapolation not in fcurve_eval.EXTRAPOLATIONS:
        return curve_keys(fc)
    hl, hr = np.empty(2 * len(x), dtype=np.float32), np.empty(2 * len(x), dtype=np.float32)
    kp.foreach_get("handle_left", hl)
    kp.foreach_get("handle_right", hr)
    return fcurve_eval.CurveKeys(x, y, hl[0::2], hl[1::2], hr[0::2], hr[1::2], interpolation, fc.extrapolation)


def evaluate_bulk(curves, times):
    """Blender's own evaluation (``fcurve.evaluate``, bit for bit) of each of ``curves`` at ``times``.

    Curves the numpy evaluator models (:func:`curve_keys`) are evaluated in bulk, once for all
    curves when they share key and handle frames (the channels of a bake); others one call a time.

    Returns
    -------
    ndarray, shape (len(times), len(curves))
    """
    return evaluate_sets([curves], [times])[0]


# Values one shared solve may hold (curves × times): sets beyond it are solved again.
_GROUP_VALUES = 4_000_000


def evaluate_sets(curve_sets, times_list, keys=None):
    """:func:`evaluate_bulk` of each list of curves in ``curve_sets`` at its own times (``keys``:
    their :func:`curve_keys` where the caller has them, as :func:`written_keys`).

    Neighbouring sets at the same times whose curves all share key and handle frames (the
    bones of one bake) are evaluated together: one parameter solve for all their channels.

    Returns
    -------
    list of ndarray, shape (len(times_i), len(curve_sets[i]))
    """
    times_list = [np.asarray(t, dtype=np.float64) for t in times_list]
    if keys is None:
        keys = [[curve_keys(fc) for fc in cs] for cs in curve_sets]
    shared = [bool(ks) and all(k is not None for k in ks) and _shared(ks) for ks in keys]
    out, i = [], 0
    while i < len(curve_sets):
        j, t, width = i + 1, times_list[i], len(keys[i])
        while (shared[i] and j < len(curve_sets) and shared[j] and (width + len(keys[j])) * len(t) <= _GROUP_VALUES
               and np.array_equal(times_list[j], t) and _shared([keys[i][0], keys[j][0]])):
            width += len(keys[j])
            j += 1
        if shared[i]:
            group = [k for ks in keys[i:j] for k in ks]
            stack = lambda name: np.stack([getattr(k, name) for k in group], axis=1)   # noqa: E731
            k0 = group[0]
            values = fcurve_eval.evaluate_shared(k0.x, k0.lx, k0.rx, stack("y"), stack("ly"), stack("ry"),
                                                 k0.interpolation, k0.extrapolation, t)
            ends = np.cumsum([len(ks) for ks in keys[i:j]])
            out += np.split(values, ends[:-1], axis=1)
        else:
            values = np.empty((len(t), len(keys[i])))
            for c, (fc, k) in enumerate(zip(curve_sets[i], keys[i])):
                values[:, c] = fcurve_eval.evaluate(k, t) if k is not None else list(map(fc.evaluate, t.tolist()))
            out.append(values)
        i = j
    return out


def _shared(keys):
    """Whether ``keys`` give one frame cubic per segment: the same key frames, interpolation and
    the handle frames that matter (the outer end handles only under LINEAR extrapolation)."""
    k0 = keys[0]
    left, right = (slice(None),) * 2 if k0.extrapolation == "LINEAR" else (slice(1, None), slice(None, -1))
    return all(len(k.x) == len(k0.x) and k.extrapolation == k0.extrapolation and np.array_equal(k.x, k0.x)
               and np.array_equal(k.lx[left], k0.lx[left]) and np.array_equal(k.rx[right], k0.rx[right])
               and np.array_equal(k.interpolation, k0.interpolation) for k in keys[1:])


def evaluate_curves(curves, length, frames, current):
    """Values of F-curves (dict index -> fcurve) at ``frames``: array (n, length), Blender's own
    interpolation (:func:`evaluate_bulk`); ``current[i]`` where component ``i`` has no curve."""
    out = np.empty((len(frames), length))
    keyed = sorted(curves)
    if keyed:
        out[:, keyed] = evaluate_bulk([curves[i] for i in keyed], frames)
    for i in set(range(length)) - set(keyed):
        out[:, i] = current[i]
    return out


def evaluate_channel(target, prop, length, frames, curves=None):
    """Values of ``target``'s channel ``prop`` at ``frames`` from its F-curves (default: those of its
    assigned action; the current value where a component is unkeyed)."""
    pool = target.curves() if curves is None else curves
    found = {fc.array_index: fc for fc in target.own(pool, prop)}
    return evaluate_curves(found, length, list(map(float, frames)), list(getattr(target.owner, prop)))


def rotations_to_quaternions(path, mode, values, frames):
    """Quaternions (K, 4) from rotation channel values (K, 3 or 4) keyed at ``frames``.

    Raises ``ValueError`` naming the frame when a value is no rotation (a zero
    quaternion or axis).
    """
    if path == "rotation_euler":
        return core.from_euler(values, mode)
    norms = np.linalg.norm(values if path == "rotation_quaternion" else values[:, 1:], axis=1)
    if (norms == 0).any():
        f = frames[int(np.argmax(norms == 0))]
        what = "quaternion" if path == "rotation_quaternion" else "axis"
        raise Refused([refusal(f"the {path} key at frame {f:g} has a zero {what} and is no rotation",
                               path, f"frame {f:g}")])
    if path == "rotation_quaternion":
        return core.normalize(values)
    return core.from_axis_angle(values[:, 1:], values[:, 0])


def keyed_rotations(target, curves=None, mode=None):
    """Key frames of ``target``'s rotation channel and the orientation keyed at each.

    Reads the local rotation in rotation ``mode`` (default: the target's; quaternion,
    any of the six Euler orders, axis-angle) from ``curves`` (default: its own
    F-curves) and converts it with ``addon.core``.

    Returns
    -------
    frames : ndarray, shape (K,), sorted
    quats : ndarray, shape (K, 4)
    """
    mode = mode or target.rotation_mode
    pool = target.curves() if curves is None else curves
    path, length = rotation_path(mode)
    frames = sorted({kp.co[0] for fc in target.own(pool, path) for kp in fc.keyframe_points})
    if not frames:
        return np.zeros(0), np.zeros((0, 4))
    values = evaluate_channel(target, path, length, frames, pool)
    frames = np.array(frames, dtype=np.float64)
    return frames, rotations_to_quaternions(path, mode, values, frames)
