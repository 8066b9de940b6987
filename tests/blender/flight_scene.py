"""Shared scene set-up for the bake tests: a camera keyed as an animator keys it."""

import bpy
import numpy as np

from addon import core
from addon.blender.animation import keyframes
from addon.samples.flights import gimbal_dive


def keyed_camera(name="Cam", mode="XYZ", flight=None):
    """A camera keyed at the gimbal dive's poses in rotation ``mode`` (Blender's keying)."""
    flight = flight or gimbal_dive()
    cam = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = mode
    if mode == "QUATERNION":
        path, values = "rotation_quaternion", flight.quaternions
    elif mode == "AXIS_ANGLE":
        axis, angle = core.to_axis_angle(flight.quaternions)
        path, values = "rotation_axis_angle", np.column_stack([angle, axis])
    else:
        from addon.blender.compare.native import euler_keys
        path, values = "rotation_euler", euler_keys(flight.quaternions, mode)
    keyframes.key_property(cam, path, flight.frames, values)
    keyframes.key_property(cam, "location", flight.frames, flight.locations)
    return cam


def run(op, obj, **kw):
    """Call bpy.ops.qflight.<op> headless on ``obj`` with EXEC_DEFAULT."""
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj]):
        return getattr(bpy.ops.qflight, op)("EXEC_DEFAULT", **kw)


def curve_snapshot(curves):
    """Everything about a set of F-curves: paths, keys, handles, interpolation."""
    out = {}
    for fc in curves:
        n = len(fc.keyframe_points)
        co = np.empty(2 * n, dtype=np.float32)
        hl = np.empty(2 * n, dtype=np.float32)
        hr = np.empty(2 * n, dtype=np.float32)
        fc.keyframe_points.foreach_get("co", co)
        fc.keyframe_points.foreach_get("handle_left", hl)
        fc.keyframe_points.foreach_get("handle_right", hr)
        interp = [kp.interpolation for kp in fc.keyframe_points]
        out[(fc.data_path, fc.array_index)] = (co.tolist(), hl.tolist(), hr.tolist(), interp)
    return out


def evaluated_rotations(obj, frames):
    """World orientation the depsgraph gives at each frame (restores the current frame)."""
    sc = bpy.context.scene
    keep = sc.frame_current, sc.frame_subframe
    out = []
    for f in frames:
        sc.frame_set(int(np.floor(f)), subframe=float(f - np.floor(f)))
        out.append(tuple(obj.matrix_world.to_quaternion()))
    sc.frame_set(keep[0], subframe=keep[1])
    return np.array(out)
