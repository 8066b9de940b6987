"""qflight.measure, headless: reads keyed rotations in every mode, reports, refuses bad input."""

import bpy
import numpy as np
import pytest

from addon import core
from addon.blender.fcurves import keyed_rotations, object_fcurves

KEY_FRAMES = [1, 13, 30, 42]
POSES = core.from_euler(np.radians([(80, 5, 0), (70, 30, 45), (60, 80, 100), (85, 20, 160)]), "XYZ")
MODES = list(core.ORDERS) + ["QUATERNION", "AXIS_ANGLE"]


def keyed_object(mode, poses=POSES, frames=KEY_FRAMES, name="Cam"):
    obj = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = mode
    for f, q in zip(frames, poses):
        if mode == "QUATERNION":
            obj.rotation_quaternion = tuple(q)
            obj.keyframe_insert("rotation_quaternion", frame=f)
        elif mode == "AXIS_ANGLE":
            axis, angle = core.to_axis_angle(q)
            obj.rotation_axis_angle = (angle, *axis)
            obj.keyframe_insert("rotation_axis_angle", frame=f)
        else:
            obj.rotation_euler = tuple(core.to_euler(q, mode))
            obj.keyframe_insert("rotation_euler", frame=f)
    return obj


def run_measure(obj, **kw):
    with bpy.context.temp_override(active_object=obj, object=obj):
        return bpy.ops.qflight.measure("EXEC_DEFAULT", **kw)


@pytest.mark.parametrize("mode", MODES)
def test_keyed_rotations_in_every_mode(mode):
    obj = keyed_object(mode)
    frames, quats = keyed_rotations(obj)
    assert np.array_equal(frames, KEY_FRAMES)
    assert np.all(core.angle_between(quats, POSES) < 1e-5)          # float32 keys


@pytest.mark.parametrize("method", list(core.METHODS))
def test_report_matches_the_core_figures(registered, method):
    obj = keyed_object("XYZ")
    assert run_measure(obj, method=method, samples_per_frame=2) == {"FINISHED"}
    frames, quats = keyed_rotations(obj)
    t = np.arange(1, 42.25, 0.5)
    peak = core.metrics.speed_figures(core.sample(quats, frames, t, method), t)["peak"]
    assert obj.qflight.last_report.startswith(f"{method} through 4 keys: peak {peak:.2f}°/frame")


def test_defaults_to_the_objects_method(registered):
    obj = keyed_object("QUATERNION")
    obj.qflight.method = "SLERP"
    run_measure(obj)
    assert obj.qflight.last_report.startswith("SLERP")


def test_no_active_object_fails_poll(registered):
    with bpy.context.temp_override(active_object=None, object=None):
        assert not bpy.ops.qflight.measure.poll()
        with pytest.raises(RuntimeError, match="context is incorrect|No active object"):
            bpy.ops.qflight.measure()


def test_object_without_keys_is_refused_and_unchanged(registered):
    obj = bpy.data.objects.new("Empty", None)
    bpy.context.scene.collection.objects.link(obj)
    obj.qflight.last_report = "earlier"
    with pytest.raises(RuntimeError, match="'Empty' has 0 rotation keys: key its rotation at two or more frames"):
        run_measure(obj)
    assert obj.qflight.last_report == "earlier" and obj.animation_data is None


def test_one_key_is_refused(registered):
    obj = keyed_object("XYZ", POSES[:1], KEY_FRAMES[:1])
    with pytest.raises(RuntimeError, match="has 1 rotation key: key its rotation at two"):
        run_measure(obj)


def test_zero_quaternion_key_is_named(registered):
    obj = keyed_object("QUATERNION")
    for fc in object_fcurves(obj):
        fc.keyframe_points[1].co[1] = 0.0          # the key at frame 13 becomes (0, 0, 0, 0)
        fc.update()
    with pytest.raises(RuntimeError, match="rotation_quaternion key at frame 13 has a zero quaternion"):
        run_measure(obj)
