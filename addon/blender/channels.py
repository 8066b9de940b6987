"""Reading animated channels: F-curve values at any frames, and keyed rotations.

Read-only companion of :mod:`.fcurves` (the one module that writes F-curves): the
values Blender's own interpolation gives, read in bulk where it can be.
"""

import numpy as np

from .. import core
from .fcurves import object_fcurves, rotation_path

__all__ = ["read_keys", "evaluate_curves", "evaluate_channel", "rotations_to_quaternions", "keyed_rotations"]


def read_keys(obj, data_path, length):
    """Key values of ``obj.<data_path>[0..length)`` in bulk: array (n_keys, length)."""
    found = {fc.array_index: fc for fc in object_fcurves(obj) if fc.data_path == data_path}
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


def evaluate_channel(obj, data_path, length, frames, curves=None):
    """Values of ``obj.<data_path>`` F-curves at ``frames`` (current value where unkeyed)."""
    pool = object_fcurves(obj) if curves is None else curves
    found = {fc.array_index: fc for fc in pool if fc.data_path == data_path}
    return evaluate_curves(found, length, list(map(float, frames)), list(getattr(obj, data_path)))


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


def keyed_rotations(obj, curves=None, mode=None):
    """Key frames of ``obj``'s rotation channel and the orientation keyed at each.

    Reads the local rotation in rotation ``mode`` (default: the object's; quaternion,
    any of the six Euler orders, axis-angle) from ``curves`` (default: its own
    F-curves) and converts it with ``addon.core``.

    Returns
    -------
    frames : ndarray, shape (K,), sorted
    quats : ndarray, shape (K, 4)
    """
    mode = mode or obj.rotation_mode
    pool = object_fcurves(obj) if curves is None else curves
    path, length = rotation_path(mode)
    frames = sorted({kp.co[0] for fc in pool if fc.data_path == path for kp in fc.keyframe_points})
    if not frames:
        return np.zeros(0), np.zeros((0, 4))
    values = evaluate_channel(obj, path, length, frames, pool)
    frames = np.array(frames, dtype=np.float64)
    return frames, rotations_to_quaternions(path, mode, values, frames)
