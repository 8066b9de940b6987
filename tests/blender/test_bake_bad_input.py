"""Bad input: a clear report, and nothing changed."""

from types import SimpleNamespace

import bpy
import numpy as np
import pytest

from addon import core
from addon.samples.flights import gimbal_dive
from addon.blender.animation import actions
from flight_scene import curve_snapshot, keyed_camera, run


@pytest.fixture
def cam(registered):
    cam = keyed_camera()
    run("capture_keys", cam)
    return cam


def state(obj):
    ad = obj.animation_data
    return (ad.action.name if ad and ad.action else None, obj.rotation_mode, obj.qflight.is_baked,
            curve_snapshot(actions.object_fcurves(obj)), sorted(a.name for a in bpy.data.actions))


def refused(obj, op, message, **kw):
    before = state(obj)
    with pytest.raises(RuntimeError, match=message):
        run(op, obj, **kw)
    assert state(obj) == before


def test_no_active_object(registered):
    with bpy.context.temp_override(active_object=None, object=None):
        for op in ("bake", "capture_keys", "add_key", "restore_keys"):
            assert not getattr(bpy.ops.qflight, op).poll()


def test_no_animation_and_no_key_poses(registered):
    obj = bpy.data.objects.new("Bare", None)
    bpy.context.scene.collection.objects.link(obj)
    refused(obj, "capture_keys", "'Bare' has no rotation or location keys to capture")
    refused(obj, "bake", "'Bare' has no key poses: capture them from its animation or add them first")


def test_one_key_pose_is_held_and_said(registered, capfd):
    obj = keyed_camera()
    obj.qflight.keys.clear()
    run("capture_keys", obj)
    while len(obj.qflight.keys) > 1:
        obj.qflight.keys.remove(1)
    assert run("bake", obj) == {"FINISHED"}
    assert "only one key pose (frame 1): the bake holds it" in capfd.readouterr().out
    fcs = {fc.array_index: fc for fc in actions.object_fcurves(obj) if fc.data_path == "rotation_quaternion"}
    held = [fcs[i].evaluate(40.0) for i in range(4)]
    assert core.angle_between(held, tuple(obj.qflight.keys[0].rotation)) < 1e-6


def test_two_poses_on_one_frame_are_merged_and_said(cam, capfd):
    cam.qflight.keys[2].frame = cam.qflight.keys[1].frame
    assert run("bake", cam) == {"FINISHED"}
    assert "merged key poses sharing frame 25 (the later one in the list is used)" in capfd.readouterr().out
    fc = next(fc for fc in actions.object_fcurves(cam) if fc.data_path == "rotation_quaternion")
    assert fc.keyframe_points[0].co[0] == 1 and fc.keyframe_points[-1].co[0] == 97


@pytest.mark.parametrize("value, message", [
    ((0.0, 0.0, 0.0, 0.0), r"key pose 3 \(frame 49\) has a zero rotation quaternion"),
    ((float("nan"), 0.0, 0.0, 1.0), r"key pose 3 \(frame 49\) has a value that is not a number"),
])
def test_nan_or_zero_quaternion(cam, value, message):
    cam.qflight.keys[2].rotation = value
    refused(cam, "bake", message)


def test_zero_quaternion_in_the_animation_is_named(registered):
    obj = keyed_camera(mode="QUATERNION")
    for fc in actions.object_fcurves(obj):
        if fc.data_path == "rotation_quaternion":
            fc.keyframe_points[1].co[1] = 0.0
            fc.update()
    refused(obj, "capture_keys", "rotation_quaternion key at frame 25 has a zero quaternion")
    assert len(obj.qflight.keys) == 0


def test_linked_object_and_linked_action(cam, tmp_path):
    lib_path = str(tmp_path / "lib.blend")
    bpy.data.libraries.write(lib_path, {cam, cam.animation_data.action})
    with bpy.data.libraries.load(lib_path, link=True) as (src, dst):
        dst.objects = ["Cam"]
        dst.actions = ["CamAction"]
    linked = next(o for o in bpy.data.objects if o.library is not None)
    bpy.context.scene.collection.objects.link(linked)
    with pytest.raises(RuntimeError, match="'Cam' is linked from a library and cannot be edited: make it local"):
        run("bake", linked)
    local = keyed_camera("Local")
    run("capture_keys", local)
    local.animation_data.action = next(a for a in bpy.data.actions if a.library is not None)
    refused(local, "bake", "the action 'CamAction' of 'Local' is linked from a library: make it local first")


def test_nla_tweak_mode(cam):
    ad = cam.animation_data
    track = ad.nla_tracks.new()
    track.strips.new("strip", 1, ad.action)
    ad.use_tweak_mode = True
    refused(cam, "bake", "'Cam' is in NLA tweak mode: leave tweak mode first")
    ad.use_tweak_mode = False


def test_rotation_constraint_bakes_and_warns(cam, capfd):
    target = bpy.data.objects.new("Target", None)
    bpy.context.scene.collection.objects.link(target)
    con = cam.constraints.new("TRACK_TO")
    con.target = target
    assert run("bake", cam) == {"FINISHED"}
    assert "constraints override the baked rotation: Track To" in capfd.readouterr().out
    assert cam.qflight.is_baked


def test_a_million_frames_is_refused_quickly(cam):
    import time
    cam.qflight.keys[-1].frame = 1_000_001
    t0 = time.perf_counter()
    refused(cam, "bake", r"the key range spans 1e\+06 frames; at 1 sample\(s\) per frame that is "
                         r"1,000,001 samples, more than the 1,000,000 a bake may write")
    assert time.perf_counter() - t0 < 1.0


def test_restore_without_a_bake(cam):
    with bpy.context.temp_override(active_object=cam, object=cam):
        assert not bpy.ops.qflight.restore_keys.poll()


def test_keys_beyond_blenders_frames_are_refused_at_capture(registered):
    # Blender plays frames -1,048,574 .. 1,048,574 only; past them the scene clamps the frame and
    # every pose would be read at the limit.
    base = gimbal_dive()
    far = SimpleNamespace(frames=np.asarray(base.frames, dtype=float) + 2_000_000, quaternions=base.quaternions,
                          locations=base.locations)
    cam = keyed_camera(flight=far)
    refused(cam, "capture_keys", r"'Cam' has keys at frame 2000001, outside the frames Blender plays "
                                 r"\(numbers from -1048574 to 1048574 \(subframes allowed\)\): move its keys inside")
    assert len(cam.qflight.keys) == 0
