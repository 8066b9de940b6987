"""F-curve access that works on Blender 4.2 (legacy actions) and 4.4+ (slotted actions).

On 5.0 ``Action.fcurves`` is gone; curves live in a channelbag per action slot
(../shared/blender-api-notes.md section 2). This is the one module that touches
F-curves directly.
"""

import bpy
import numpy as np

__all__ = ["object_fcurves", "rotation_channel", "evaluate_channel", "key_property", "keyed_rotations"]

_ROT_PATH = {"QUATERNION": ("rotation_quaternion", 4), "AXIS_ANGLE": ("rotation_axis_angle", 4)}


def rotation_channel(obj):
    """``(data_path, length)`` of the rotation channel ``obj.rotation_mode`` uses."""
    return _ROT_PATH.get(obj.rotation_mode, ("rotation_euler", 3))


def object_fcurves(obj):
    """F-curves that animate ``obj`` (empty list when it has none)."""
    ad = obj.animation_data
    if ad is None or ad.action is None:
        return []
    if not hasattr(ad, "action_slot"):               # 4.2: legacy action
        return list(ad.action.fcurves)
    slot = ad.action_slot
    if slot is None:
        return []
    for layer in ad.action.layers:
        for strip in layer.strips:
            bag = strip.channelbag(slot)
            if bag is not None:
                return list(bag.fcurves)
    return []


def evaluate_channel(obj, data_path, length, frames):
    """Values of ``obj.<data_path>`` F-curves at ``frames``: array (len(frames), length).

    Channels without an F-curve keep the property's current value. ``fc.evaluate``
    costs about 0.3 µs a call and has no bulk form, so this loops per frame and
    channel; it reads Blender's own interpolation, which is the point.
    """
    curves = {fc.array_index: fc for fc in object_fcurves(obj) if fc.data_path == data_path}
    current = list(getattr(obj, data_path))
    out = np.empty((len(frames), length))
    for i in range(length):
        fc = curves.get(i)
        out[:, i] = [fc.evaluate(f) for f in frames] if fc else current[i]
    return out


def key_property(obj, data_path, frames, values):
    """Key ``obj.<data_path>`` at each frame as an animator does (``keyframe_insert``).

    This gives exactly the curves Blender's own keying writes: the user's default
    interpolation (Bezier) and auto-clamped handles. It costs about 0.7 ms a key, so it
    is for a few key poses, not for baking every frame.
    """
    for f, v in zip(frames, values):
        setattr(obj, data_path, tuple(float(x) for x in v))
        obj.keyframe_insert(data_path, frame=float(f))


def keyed_rotations(obj):
    """Key frames of ``obj``'s rotation channel and the orientation keyed at each.

    Reads the local rotation in whatever mode the object uses (quaternion, any of
    the six Euler orders, axis-angle) and converts it with ``addon.core``.

    Returns
    -------
    frames : ndarray, shape (K,), sorted
    quats : ndarray, shape (K, 4)

    Raises
    ------
    ValueError
        When a keyed value is no rotation (a zero quaternion or axis).
    """
    from .. import core

    path, length = rotation_channel(obj)
    curves = [fc for fc in object_fcurves(obj) if fc.data_path == path]
    frames = sorted({kp.co[0] for fc in curves for kp in fc.keyframe_points})
    if not frames:
        return np.zeros(0), np.zeros((0, 4))
    values = evaluate_channel(obj, path, length, frames)
    frames = np.array(frames, dtype=np.float64)
    if path == "rotation_euler":
        return frames, core.from_euler(values, obj.rotation_mode)
    norms = np.linalg.norm(values if path == "rotation_quaternion" else values[:, 1:], axis=1)
    if (norms == 0).any():
        f = frames[int(np.argmax(norms == 0))]
        what = "quaternion" if path == "rotation_quaternion" else "axis"
        raise ValueError(f"the {path} key at frame {f:g} has a zero {what} and is no rotation")
    if path == "rotation_quaternion":
        return frames, core.normalize(values)
    return frames, core.from_axis_angle(values[:, 1:], values[:, 0])
