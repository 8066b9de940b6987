"""F-curve access on Blender 4.2 (legacy actions) and 4.4+ (slotted actions).

On 5.0 ``Action.fcurves`` is gone; curves live in a channelbag per action slot
(../shared/blender-api-notes.md section 2). This is the one module that creates,
writes and removes F-curves; the rest of the add-on calls it. Reading what the
curves hold (values at frames, keyed rotations) is :mod:`.channels`.
"""

import bpy
import numpy as np

from ..core.hermite import bezier_keys

__all__ = ["object_fcurves", "action_fcurves", "rotation_channel", "rotation_path", "key_property",
           "assign_action", "slot_identifier", "remove_fcurves", "write_channels", "ROTATION_PATHS",
           "ensure_action", "copy_curves", "write_bezier_channels", "write_bezier_keys", "sample_curves"]

_ROT_PATH = {"QUATERNION": ("rotation_quaternion", 4), "AXIS_ANGLE": ("rotation_axis_angle", 4)}
ROTATION_PATHS = ("rotation_quaternion", "rotation_euler", "rotation_axis_angle")
_SLOTTED = hasattr(bpy.types, "ActionSlot")
_INTERP = bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items


def rotation_path(mode):
    """``(data_path, length)`` of the rotation channel that rotation ``mode`` uses."""
    return _ROT_PATH.get(mode, ("rotation_euler", 3))


def rotation_channel(obj):
    """``(data_path, length)`` of the rotation channel ``obj.rotation_mode`` uses."""
    return rotation_path(obj.rotation_mode)


def _channelbag(action, slot_ident, ensure=False):
    if slot_ident is None:
        return None
    slot = next((s for s in action.slots if s.identifier == slot_ident), None)
    if slot is None:
        return None
    for layer in action.layers:
        for strip in layer.strips:
            bag = strip.channelbag(slot, ensure=ensure) if ensure else strip.channelbag(slot)
            if bag is not None:
                return bag
    return None


def action_fcurves(action, slot_ident=None):
    """F-curves of ``action`` (for the slot ``slot_ident`` on 4.4+)."""
    if action is None:
        return []
    if not _SLOTTED:
        return list(action.fcurves)
    bag = _channelbag(action, slot_ident)
    return list(bag.fcurves) if bag is not None else []


def slot_identifier(obj):
    """Identifier of the action slot ``obj`` uses (None on 4.2 or when unassigned)."""
    ad = obj.animation_data
    if not _SLOTTED or ad is None or ad.action_slot is None:
        return None
    return ad.action_slot.identifier


def object_fcurves(obj):
    """F-curves that animate ``obj`` (empty list when it has none)."""
    ad = obj.animation_data
    if ad is None or ad.action is None:
        return []
    return action_fcurves(ad.action, slot_identifier(obj))


def assign_action(obj, action, slot_ident=None):
    """Make ``action`` (or None) animate ``obj``, with the slot ``slot_ident`` on 4.4+."""
    ad = obj.animation_data or obj.animation_data_create()
    ad.action = action
    if _SLOTTED and action is not None and slot_ident is not None:
        slot = next((s for s in action.slots if s.identifier == slot_ident), None)
        if slot is not None:
            ad.action_slot = slot


def ensure_action(obj, name):
    """The action animating ``obj``, created (named ``name``) if there is none."""
    ad = obj.animation_data or obj.animation_data_create()
    if ad.action is None:
        ad.action = bpy.data.actions.new(name)
    return ad.action


_KEY_FIELDS = (("co", 2, np.float32), ("handle_left", 2, np.float32), ("handle_right", 2, np.float32),
               ("interpolation", 1, np.int32), ("handle_left_type", 1, np.int32),
               ("handle_right_type", 1, np.int32), ("easing", 1, np.int32))


def copy_curves(curves, obj, data_path, group="Object Transforms"):
    """Copy F-curves (``data_path``'s, from any action) exactly into ``obj``'s action:
    keys, handles, handle types, interpolation and easing, in bulk."""
    for src in (fc for fc in curves if fc.data_path == data_path):
        n = len(src.keyframe_points)
        dst = _ensure_fcurve(obj, data_path, src.array_index, group)
        dst.keyframe_points.clear()
        dst.keyframe_points.add(n)
        for name, width, dtype in _KEY_FIELDS:
            buf = np.empty(width * n, dtype=dtype)
            src.keyframe_points.foreach_get(name, buf)
            dst.keyframe_points.foreach_set(name, buf)
        dst.extrapolation = src.extrapolation
        dst.update()


def remove_fcurves(obj, data_paths):
    """Remove ``obj``'s F-curves for ``data_paths`` from its assigned action."""
    ad = obj.animation_data
    if ad is None or ad.action is None:
        return
    if _SLOTTED:
        bag = _channelbag(ad.action, slot_identifier(obj))
        if bag is None:
            return
        collection = bag.fcurves
    else:
        collection = ad.action.fcurves
    for fc in [fc for fc in collection if fc.data_path in data_paths]:
        collection.remove(fc)


def _ensure_fcurve(obj, data_path, index, group):
    action = obj.animation_data.action
    if hasattr(action, "fcurve_ensure_for_datablock"):      # 4.4+: creates layer, strip, slot
        kw = {"group_name": group} if bpy.app.version >= (5, 0, 0) else {}
        fc = action.fcurve_ensure_for_datablock(obj, data_path, index=index, **kw)
        if bpy.app.version < (5, 0, 0) and fc.group is None:
            bag = _channelbag(action, slot_identifier(obj))
            grp = bag.groups.get(group) or bag.groups.new(group)
            fc.group = grp
        return fc
    fc = action.fcurves.find(data_path, index=index)          # 4.2 legacy
    return fc or action.fcurves.new(data_path, index=index, action_group=group)


def write_channels(obj, data_path, frames, values, group="Object Transforms"):
    """Replace the keys of ``obj.<data_path>[i]`` with LINEAR keys, in bulk.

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
        fc = _ensure_fcurve(obj, data_path, i, group)
        if len(fc.keyframe_points) != n:        # a re-bake of the same length rewrites in place
            fc.keyframe_points.clear()
            fc.keyframe_points.add(n)
        co[1::2] = values[:, i]
        fc.keyframe_points.foreach_set("co", co)
        fc.keyframe_points.foreach_set("interpolation", linear)
        fc.update()


def write_bezier_channels(obj, data_path, frames, values, velocities, group="Object Transforms"):
    """Replace the keys of ``obj.<data_path>[i]`` with Bezier keys whose FREE handles sit a
    third of each interval away along ``velocities`` (per frame): every segment is then
    exactly the cubic Hermite curve through the keys with those velocities.

    ``frames`` (K,), ``values`` and ``velocities`` (K, channels).
    """
    vel = np.asarray(velocities, dtype=np.float64)
    write_bezier_keys(obj, data_path, bezier_keys(frames, values, vel, vel), np.zeros(len(frames), bool), group)


_HANDLE_TYPES = bpy.types.Keyframe.bl_rna.properties["handle_left_type"].enum_items


def write_bezier_keys(obj, data_path, keys, aligned, group="Object Transforms"):
    """Replace the keys of ``obj.<data_path>[i]`` with the Bezier keys ``keys``, in bulk.

    ``keys`` has ``x`` (n,), ``y`` (n, channels) and handles ``lx``, ``ly``, ``rx``,
    ``ry`` (as :class:`addon.core.hermite.BezierKeys`); ``aligned`` (n,) bool gives
    ALIGNED handles (the curve is C1 there) or FREE ones (its slope jumps there).
    Handle types are set before the handles, then ``fc.update()`` (Blender realigns
    ALIGNED pairs, which are collinear already, and leaves FREE ones as they are).
    """
    n = len(keys.x)
    types = np.where(np.asarray(aligned, dtype=bool), _HANDLE_TYPES["ALIGNED"].value,
                     _HANDLE_TYPES["FREE"].value).astype(np.int32)
    bezier = np.full(n, _INTERP["BEZIER"].value, dtype=np.int32)
    co, hl, hr = (np.empty(2 * n, dtype=np.float32) for _ in range(3))
    co[0::2], hl[0::2], hr[0::2] = keys.x, keys.lx, keys.rx
    for i in range(keys.y.shape[1]):
        fc = _ensure_fcurve(obj, data_path, i, group)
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


def _scratch_collection(action):
    """An F-curve collection of ``action`` owned by no object (a slot of its own on 4.4+)."""
    if not _SLOTTED:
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
            for name, width, dtype in _KEY_FIELDS:
                buf = np.empty(width * n, dtype=dtype)
                src.keyframe_points.foreach_get(name, buf)
                if width == 2:
                    buf[0::2] *= per_frame
                elif name.endswith("_type"):
                    buf[:] = _HANDLE_TYPES["FREE"].value
                dst.keyframe_points.foreach_set(name, buf)
            dst.extrapolation = src.extrapolation
            dst.update()
            dst.convert_to_samples(lo, hi + 1)          # the end is exclusive
            dst.sampled_points.foreach_get("co", pts)
            out[:, c] = pts[1::2]
    finally:
        bpy.data.actions.remove(action)
    return np.arange(lo, hi + 1) / per_frame, out


def key_property(obj, data_path, frames, values):
    """Key ``obj.<data_path>`` at each frame as an animator does (``keyframe_insert``).

    This gives exactly the curves Blender's own keying writes: the user's default
    interpolation (Bezier) and auto-clamped handles. It costs about 0.7 ms a key, so it
    is for a few key poses, not for baking every frame.
    """
    for f, v in zip(frames, values):
        setattr(obj, data_path, tuple(float(x) for x in v))
        obj.keyframe_insert(data_path, frame=float(f))
