"""A camera carried by a bone (``parent_type`` BONE): Capture and Bake on the camera work on its world
rotation and write the bone that turns it; two turning bones are refused by name.

Oracle: the camera's world rotation the depsgraph gives (mathutils) and the test's own numpy SQUAD
through the world rotations it had at the key times before the bake."""

import bpy
import numpy as np
import pytest
from mathutils import Quaternion

from bone_rig import KEY_FRAMES, SUBFRAMES, angle_deg, key_bone, oracle, quats_of, set_frame
from flight_scene import curve_snapshot, run
from addon.blender.animation import actions

TILTS = [Quaternion((1, 0, 0), a) for a in (0.0, 0.9, -0.4, 1.3, 0.2)]
PANS = [Quaternion((0, 0, 1), a) for a in (0.0, 1.2, 2.6, 1.5, 0.3)]


def camera_rig():
    """A pan/tilt head: Pan (about Z) carries Tilt, which carries the camera (parent type Bone)."""
    data = bpy.data.armatures.new("HeadData")
    rig = bpy.data.objects.new("Head", data)
    bpy.context.scene.collection.objects.link(rig)
    rig.rotation_euler = (0.0, 0.0, 0.7)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    pan = data.edit_bones.new("Pan")
    pan.head, pan.tail = (0, 0, 0), (0, 0, 1)
    tilt = data.edit_bones.new("Tilt")
    tilt.head, tilt.tail, tilt.roll, tilt.parent = (0, 0, 1), (0, 0.6, 1.2), 0.2, pan
    bpy.ops.object.mode_set(mode="OBJECT")
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.parent, cam.parent_type, cam.parent_bone = rig, "BONE", "Tilt"
    cam.rotation_euler = (1.4, 0.0, 0.3)                 # the camera's own, fixed, mounting
    return rig, cam


def world_quats(obj, times):
    sc = bpy.context.scene
    keep = sc.frame_current
    out = []
    for t in times:
        set_frame(t)
        out.append(np.array(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).matrix_world))
    sc.frame_set(keep)
    return quats_of(out)


@pytest.mark.parametrize("method", ["SLERP", "SQUAD"])
def test_camera_on_a_bone_bakes_its_world_rotation_into_the_bone(registered, method):
    rig, cam = camera_rig()
    key_bone(rig, "Tilt", poses=TILTS)
    bpy.ops.object.mode_set(mode="OBJECT")
    bpy.context.view_layer.objects.active = cam
    before = curve_snapshot(actions.object_fcurves(rig))
    keys = world_quats(cam, KEY_FRAMES)
    t = np.arange(KEY_FRAMES[0], KEY_FRAMES[-1] + 1e-9, 1.0 / SUBFRAMES)
    assert run("capture_keys", cam) == {"FINISHED"}
    assert len(rig.pose.bones["Tilt"].qflight.keys) == len(KEY_FRAMES) and not cam.qflight.keys
    assert run("bake", cam, method=method, tolerance_deg=0.0) == {"FINISHED"}
    assert rig.pose.bones["Tilt"].qflight.is_baked and not cam.qflight.is_baked
    assert cam.animation_data is None                                   # the camera itself is untouched
    err = angle_deg(world_quats(cam, t), oracle(keys, np.array(KEY_FRAMES), t, method))
    assert err.max() < 0.01
    assert angle_deg(world_quats(cam, KEY_FRAMES), keys).max() < 1e-3
    assert run("restore_keys", cam) == {"FINISHED"}
    assert curve_snapshot(actions.object_fcurves(rig)) == before
    assert rig.animation_data.action.name == "HeadAction"


def test_two_turning_bones_are_refused_by_name(registered):
    rig, cam = camera_rig()
    key_bone(rig, "Tilt", poses=TILTS)
    key_bone(rig, "Pan", poses=PANS)
    bpy.ops.object.mode_set(mode="OBJECT")
    msg = ("'Cam' rides bone 'Tilt' of 'Head', and bone 'Tilt', bone 'Pan' turn it: bake the bones on the "
           "armature (bake --object 'Head' --bone 'Tilt' --bone 'Pan')")
    assert len(msg) <= 200
    for op in ("capture_keys", "bake"):
        with pytest.raises(RuntimeError, match=msg.replace("(", r"\(").replace(")", r"\)")):
            run(op, cam)
    assert not rig.pose.bones["Tilt"].qflight.keys


def test_a_camera_on_a_still_bone_is_the_camera(registered):
    rig, cam = camera_rig()
    cam.rotation_mode = "QUATERNION"
    for f, q in zip(KEY_FRAMES, TILTS):
        cam.rotation_quaternion = q
        cam.keyframe_insert("rotation_quaternion", frame=f)
    assert run("capture_keys", cam) == {"FINISHED"}
    assert len(cam.qflight.keys) == len(KEY_FRAMES)
