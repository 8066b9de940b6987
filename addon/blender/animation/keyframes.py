"""Writing keyframes in bulk: LINEAR and Bezier keys, exact copies, and keying as an animator does.

The F-curves are found or created by :mod:`.actions`; every write is one
``foreach_set`` per field and channel, then ``fcurve.update()``.
"""

import bpy
import numpy as np

from ...core.hermite import bezier_keys
from .actions import ensure_fcurve

__all__ = ["KEY_FIELDS", "HANDLE_TYPES", "INTERPOLATION_VALUES", "write_channels", "write_bezier_channels", "write_bezier_keys",
           "copy_curves", "key_property"]

_INTERP = bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items
INTERPOLATION_VALUES = {item.identifier: item.value for item in _INTERP}
HANDLE_TYPES = bpy.types.Keyframe.bl_rna.properties["handle_left_type"].enum_items


KEY_FIELDS = (("co", 2, np.float32), ("handle_left", 2, np.float32), ("handle_right", 2, np.float32),
               ("interpolation", 1, np.int32), ("handle_left_type", 1, np.int32),
               ("handle_right_type", 1, np.int32), ("easing", 1, np.int32))


def copy_curves(curves, idb, data_path, group="Object Transforms"):
    """Copy F-curves (``data_path``'s, from any action) exactly into the ID ``idb``'s action:
    keys, handles, handle types, interpolation and easing, in bulk."""
    for src in (fc for fc in curves if fc.data_path == data_path):
        n = len(src.keyframe_points)
        dst = ensure_fcurve(idb, data_path, src.array_index, group)
        dst.keyframe_points.clear()
        dst.keyframe_points.add(n)
        for name, width, dtype in KEY_FIELDS:
            buf = np.empty(width * n, dtype=dtype)
            src.keyframe_points.foreach_get(name, buf)
            dst.keyframe_points.foreach_set(name, buf)
        dst.extrapolation = src.extrapolation
        dst.update()


def write_channels(idb, data_path, frames, values, group="Object Transforms"):
    """Replace the keys of the ID ``idb``'s channel ``data_path`` [i] with LINEAR keys, in bulk.

    ``frames`` (n,) and ``values`` (n, channels). ``keyframe_points.add`` ignores the
    user's interpolation preference and defaults to BEZIER, so LINEAR is set
    explicitly (as enum ints: ``foreach_set`` rejects strings). ``fc.update()`` is
    required after ``foreach_set``, or handles stay at (0, 0) and ``evaluate`` is wrong.
    """
    frames = np.asarray(frames, dtype=np.float32)
    values = np.asarray(values)
    n = len(frames)
    co = np.empty(2 * n, dtype=np.float32)
    co[0::2] = frames
    linear = np.full(n, _INTERP["LINEAR"].value, dtype=np.int32)
    for i in range(values.shape[1]):
        fc = ensure_fcurve(idb, data_path, i, group)
        if len(fc.keyframe_points) != n:        # a re-bake of the same length rewrites in place
            fc.keyframe_points.clear()
            fc.keyframe_points.add(n)
        co[1::2] = values[:, i]
        fc.keyframe_points.foreach_set("co", co)
        fc.keyframe_points.foreach_set("interpolation", linear)
        fc.update()


def write_bezier_channels(idb, data_path, frames, values, velocities, group="Object Transforms"):
    """Replace the keys of the ID ``idb``'s channel ``data_path`` [i] with Bezier keys whose FREE handles sit a
    third of each interval away along ``velocities`` (per frame): every segment is then
    exactly the cubic Hermite curve through the keys with those velocities.

    ``frames`` (K,), ``values`` and ``velocities`` (K, channels).
    """
    vel = np.asarray(velocities, dtype=np.float64)
    write_bezier_keys(idb, data_path, bezier_keys(frames, values, vel, vel), np.zeros(len(frames), bool), group)


def write_bezier_keys(idb, data_path, keys, aligned, group="Object Transforms"):
    """Replace the keys of the ID ``idb``'s channel ``data_path`` [i] with the Bezier keys ``keys``, in bulk.

    ``keys`` has ``x`` (n,), ``y`` (n, channels) and handles ``lx``, ``ly``, ``rx``,
    ``ry`` (as :class:`addon.core.hermite.BezierKeys`); ``aligned`` (n,) bool gives
    ALIGNED handles (the curve is C1 there) or FREE ones (its slope jumps there).
    Handle types are set before the handles, then ``fc.update()`` (Blender realigns
    ALIGNED pairs, which are collinear already, and leaves FREE ones as they are).
    """
    n = len(keys.x)
    types = np.where(np.asarray(aligned, dtype=bool), HANDLE_TYPES["ALIGNED"].value,
                     HANDLE_TYPES["FREE"].value).astype(np.int32)
    bezier = np.full(n, _INTERP["BEZIER"].value, dtype=np.int32)
    co, hl, hr = (np.empty(2 * n, dtype=np.float32) for _ in range(3))
    co[0::2], hl[0::2], hr[0::2] = keys.x, keys.lx, keys.rx
    for i in range(keys.y.shape[1]):
        fc = ensure_fcurve(idb, data_path, i, group)
        if len(fc.keyframe_points) != n:
            fc.keyframe_points.clear()
            fc.keyframe_points.add(n)
        co[1::2], hl[1::2], hr[1::2] = keys.y[:, i], keys.ly[:, i], keys.ry[:, i]
        kp = fc.keyframe_points
        kp.foreach_set("co", co)
        kp.foreach_set("interpolation", bezier)
        kp.foreach_set("handle_left_type", types)
        kp.foreach_set("handle_right_type", types)
        kp.foreach_set("handle_left", hl)
        kp.foreach_set("handle_right", hr)
        fc.update()


def key_property(owner, data_path, frames, values):
    """Key the channel ``data_path`` of ``owner`` (an object or pose bone) at each frame as an
    animator does (``keyframe_insert``).

    This gives exactly the curves Blender's own keying writes: the user's default
    interpolation (Bezier) and auto-clamped handles. It costs about 0.7 ms a key, so it
    is for a few key poses, not for baking every frame.
    """
    for f, v in zip(frames, values):
        setattr(owner, data_path, tuple(float(x) for x in v))
        owner.keyframe_insert(data_path, frame=float(f))
