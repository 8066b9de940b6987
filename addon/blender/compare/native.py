"""Blender's native interpolation of key poses, made by Blender itself.

Keys poses the way an animator's keying does (``keyframe_insert`` with the user's
default Bezier interpolation and auto-clamped handles), then reads back what Blender
evaluates: Euler F-curves in a chosen order, or the four independent W/X/Y/Z curves
of quaternion mode (normalized afterwards, as Blender does when it builds the matrix).
"""

import bpy
import numpy as np

from ... import core
from ..animation.curves import evaluate_channel
from ..animation.keyframes import key_property
from ..animation.target import Target

__all__ = ["euler_keys", "native_orientations"]


def euler_keys(quats, order):
    """Euler triples an animator's keying leaves: each compatible with the one before."""
    out = []
    prev = None
    for q in np.asarray(quats, float):
        prev = core.to_euler(q, order) if prev is None else core.to_euler(q, order, compatible=prev)
        out.append(prev)
    return np.array(out)


def native_orientations(frames, quats, sample_frames, mode="XYZ", name="QFlightNative"):
    """Orientations Blender interpolates between key poses in rotation ``mode``.

    A temporary object and action are keyed and removed again.

    Parameters
    ----------
    frames : array_like, shape (K,)
    quats : array_like, shape (K, 4), key orientations
    sample_frames : array_like, shape (n,)
    mode : one of ``core.ORDERS`` or ``'QUATERNION'``

    Returns
    -------
    ndarray, shape (n, 4), unit quaternions
    """
    obj = bpy.data.objects.new(name, None)
    try:
        obj.rotation_mode = mode
        quats = core.make_continuous(core.normalize(quats))
        if mode == "QUATERNION":
            values, path = quats, "rotation_quaternion"
        else:
            values, path = euler_keys(quats, mode), "rotation_euler"
        key_property(obj, path, frames, values)
        got = evaluate_channel(Target(obj), path, len(values[0]), list(map(float, sample_frames)))
        if mode == "QUATERNION":
            return core.make_continuous(core.normalize(got))
        return core.make_continuous(core.from_euler(got, mode))
    finally:
        action = obj.animation_data.action if obj.animation_data else None
        bpy.data.objects.remove(obj)
        if action is not None and action.users == 0:
            bpy.data.actions.remove(action)
