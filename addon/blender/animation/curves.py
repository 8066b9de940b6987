"""Reading F-curves: key values, Blender's own evaluation at any times, keyed rotations.

Read-only companion of :mod:`.keyframes`: the values Blender's own interpolation
gives, read in bulk where it can be.
"""

import bpy
import numpy as np

from ... import core
from .actions import SLOTTED, rotation_path
from .keyframes import HANDLE_TYPES, KEY_FIELDS

__all__ = ["read_keys", "evaluate_curves", "evaluate_channel", "rotations_to_quaternions", "keyed_rotations",
           "sample_curves"]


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


def evaluate_curves(curves, length, frames, current):
    """Values of F-curves (dict index -> fcurve) at ``frames``: array (n, length).

    ``fc.evaluate`` costs about 0.3 µs a call and has no bulk form; this is Blender's
    own interpolation, which is what is being measured or read.
    """
    out = np.empty((len(frames), length))
    times = np.asarray(frames, dtype=np.float64)
    for i in range(length):
        fc = curves.get(i)
        if fc is None:
            out[:, i] = current[i]
            continue
        n = len(fc.keyframe_points)
        if n == len(times) and n > 1:
            # A curve keyed at exactly these times (a dense bake): evaluate() at a key
            # returns the key, so read them in bulk.
            co = np.empty(2 * n, dtype=np.float32)
            fc.keyframe_points.foreach_get("co", co)
            if (np.array_equal(co[0::2], times.astype(np.float32)) and fc.extrapolation == "CONSTANT"
                    and len(fc.modifiers) == 0):
                out[:, i] = co[1::2]
                continue
        out[:, i] = list(map(fc.evaluate, frames))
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
        raise ValueError(f"the {path} key at frame {f:g} has a zero {what} and is no rotation")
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


def _scratch_collection(action):
    """An F-curve collection of ``action`` owned by no object (a slot of its own on 4.4+)."""
    if not SLOTTED:
        return action.fcurves
    slot = action.slots.new(id_type="OBJECT", name="Sampling")
    strip = action.layers.new("Sampling").strips.new(type="KEYFRAME")
    return strip.channelbag(slot, ensure=True).fcurves


def sample_curves(curves, per_frame, start, end):
    """Blender's own evaluation of ``curves`` at every ``1/per_frame`` frame in [start, end].

    ``fcurve.evaluate`` costs about 0.4 µs a call and has no bulk form, but
    ``convert_to_samples`` evaluates a curve at whole frames in C. So each curve's keys
    and handles, read back as stored, are copied into a scratch action with their
    frames multiplied by ``per_frame`` (a power of two: exact in float32), sampled at
    whole frames there, and the scratch action is removed. Handle types are FREE in
    the copy, so nothing is recalculated: the copy has the very control points.

    Returns
    -------
    times : ndarray, shape (m,), the steps ``k / per_frame`` in [start, end]
    values : ndarray, shape (m, len(curves))
    """
    if per_frame < 1 or per_frame & (per_frame - 1):
        raise ValueError(f"per_frame must be a power of two, got {per_frame}")
    lo, hi = int(np.ceil(start * per_frame)), int(np.floor(end * per_frame))
    m = hi - lo + 1
    out = np.empty((m, len(curves)))
    action = bpy.data.actions.new("qflight sampling")
    try:
        scratch = _scratch_collection(action)
        pts = np.empty(2 * m, dtype=np.float32)
        for c, src in enumerate(curves):
            n = len(src.keyframe_points)
            dst = scratch.new("qflight_sampling", index=c)
            dst.keyframe_points.add(n)
            for name, width, dtype in KEY_FIELDS:
                buf = np.empty(width * n, dtype=dtype)
                src.keyframe_points.foreach_get(name, buf)
                if width == 2:
                    buf[0::2] *= per_frame
                elif name.endswith("_type"):
                    buf[:] = HANDLE_TYPES["FREE"].value
                dst.keyframe_points.foreach_set(name, buf)
            dst.extrapolation = src.extrapolation
            dst.update()
            dst.convert_to_samples(lo, hi + 1)          # the end is exclusive
            dst.sampled_points.foreach_get("co", pts)
            out[:, c] = pts[1::2]
    finally:
        bpy.data.actions.remove(action)
    return np.arange(lo, hi + 1) / per_frame, out
