"""Pose bones: capture, bake and restore a bone as an object (issue 15).

Oracle: the pose matrices the depsgraph evaluates (read with mathutils) and the test's own
numpy SLERP and Shoemake SQUAD (bone_rig.py) through the key poses the depsgraph gave
before the bake. Each case: the bone's local rotation at 8 subframes per frame follows the
method's curve (0.01° dense, the tolerance sparse); its armature-space and world poses at
every key time are unchanged; every other bone's local pose is unchanged at every frame;
restore gives back exactly what was there.
"""

import bpy
import numpy as np
import pytest

from addon.blender.animation import actions
from bone_rig import (KEY_FRAMES, PARENT_POSES, SUBFRAMES, angle_deg, key_bone, oracle, pose_matrices, quats_of,
                      rig)
from fidelity_oracle import assert_said
from flight_scene import curve_snapshot, run

BONES = ("Root", "Upper", "Lower", "Other")
DENSE_DEG = 0.01


def times():
    return np.arange(KEY_FRAMES[0], KEY_FRAMES[-1] + 1e-9, 1.0 / SUBFRAMES)


def frames():
    return np.arange(KEY_FRAMES[0] - 2, KEY_FRAMES[-1] + 3)


def snapshot(obj):
    """Everything of the armature a bake may touch (the action's curves, modes, static values)."""
    bpy.context.scene.frame_set(bpy.context.scene.frame_current)
    ad = obj.animation_data
    return dict(action=ad.action.name, curves=curve_snapshot(actions.object_fcurves(obj)),
                modes={pb.name: pb.rotation_mode for pb in obj.pose.bones},
                static={pb.name: (tuple(pb.rotation_quaternion), tuple(pb.rotation_euler),
                                  tuple(pb.rotation_axis_angle), tuple(pb.location)) for pb in obj.pose.bones},
                actions=sorted(a.name for a in bpy.data.actions))


def bake_and_check(obj, baked, method="SQUAD", tolerance=0.0, **kw):
    """Capture and bake the bones ``baked`` of ``obj``; check the flight, the key poses and every
    other bone against what the depsgraph gave before; restore and check it is exact. Returns the
    operator's bake output (stdout/stderr are the caller's)."""
    t, f = times(), frames()
    before = snapshot(obj)
    at_keys = pose_matrices(obj, BONES, KEY_FRAMES)
    every_frame = pose_matrices(obj, BONES, f)
    names = [{"name": b} for b in baked]
    assert run("capture_keys", obj, bones=names) == {"FINISHED"}
    assert run("bake", obj, bones=names, method=method, tolerance_deg=tolerance, **kw) == {"FINISHED"}
    for b in baked:
        assert obj.pose.bones[b].rotation_mode == "QUATERNION"
        keys = quats_of(at_keys[b][0])                             # the key poses Blender showed
        want = oracle(keys, np.array(KEY_FRAMES), t, method)
        got = quats_of(pose_matrices(obj, [b], t)[b][0])           # the bone's local rotation now
        err = angle_deg(got, want).max()
        assert err <= (DENSE_DEG if tolerance == 0 else tolerance + 1e-4), f"{b}: {err:.5f}° off {method}"
        assert obj.pose.bones[b].qflight.last_error_deg <= max(tolerance, DENSE_DEG)
    after_keys = pose_matrices(obj, BONES, KEY_FRAMES)
    for b in BONES:                                                # every pose at every key time
        for space in (1, 2):                                       # armature space, world
            assert np.abs(after_keys[b][space] - at_keys[b][space]).max() < 2e-5, (b, space)
    after_frames = pose_matrices(obj, [b for b in BONES if b not in baked], f)
    for b, (basis, _, _) in after_frames.items():                  # every other bone, every frame
        assert np.abs(basis - every_frame[b][0]).max() < 1e-6, b
    assert run("restore_keys", obj, bones=names) == {"FINISHED"}
    assert snapshot(obj) == before
    restored = pose_matrices(obj, BONES, f)
    for b in BONES:
        assert np.array_equal(restored[b][2], every_frame[b][2]), b


def animated_rig(mode="QUATERNION", tilted=False, parent=False):
    obj = rig(tilted=tilted)
    key_bone(obj, "Lower", mode=mode)
    key_bone(obj, "Other", poses=PARENT_POSES[::-1])                 # another bone that animates too
    if parent:
        key_bone(obj, "Upper", poses=PARENT_POSES, mode="XYZ")
    return obj


@pytest.mark.parametrize("mode", ["QUATERNION", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "AXIS_ANGLE"])
def test_each_rotation_mode(registered, mode):
    bake_and_check(animated_rig(mode), ["Lower"])


@pytest.mark.parametrize("method", ["SLERP", "SQUAD"])
def test_sparse_default_tolerance(registered, method):
    bake_and_check(animated_rig(), ["Lower"], method=method, tolerance=0.01)


def test_rest_orientation_and_a_rotating_parent(registered):
    bake_and_check(animated_rig(tilted=True, parent=True), ["Lower"])


def test_inherit_rotation_off(registered):
    obj = animated_rig(parent=True)
    obj.data.bones["Lower"].use_inherit_rotation = False
    bake_and_check(obj, ["Lower"])


def test_a_bone_constraint_is_kept_at_the_keys_and_warned(registered, capsys):
    obj = animated_rig()
    con = obj.pose.bones["Lower"].constraints.new("COPY_ROTATION")
    con.target, con.subtarget, con.influence = obj, "Other", 0.5
    bake_and_check(obj, ["Lower"])
    assert_said(capsys.readouterr().out, ["constraints override the baked rotation: Copy Rotation"])


def test_an_ik_chain_reaching_the_bone_is_warned(registered, capsys):
    obj = animated_rig()
    target = bpy.data.objects.new("Goal", None)
    bpy.context.scene.collection.objects.link(target)
    target.location = (0.5, 0.5, 2.0)
    bpy.ops.object.mode_set(mode="EDIT")
    hand = obj.data.edit_bones.new("Hand")
    hand.head, hand.tail, hand.parent, hand.use_connect = (0, 0.2, 2.5), (0, 0.2, 3.0), obj.data.edit_bones["Lower"], True
    bpy.ops.object.mode_set(mode="POSE")
    ik = obj.pose.bones["Hand"].constraints.new("IK")
    ik.target, ik.chain_count = target, 3
    assert run("capture_keys", obj, bones=[{"name": "Lower"}]) == {"FINISHED"}
    assert run("bake", obj, bones=[{"name": "Lower"}]) == {"FINISHED"}
    assert_said(capsys.readouterr().out, ["constraints override the baked rotation: IK on 'Hand'"])


def test_two_bones_in_one_step_and_one_undo(registered):
    obj = animated_rig(parent=True)
    bake_and_check(obj, ["Upper", "Lower"])
    bpy.ops.ed.undo_push(message="restored")
    assert run("capture_keys", obj, bones=[{"name": "Upper"}, {"name": "Lower"}]) == {"FINISHED"}
    bpy.ops.ed.undo_push(message="captured")
    assert run("bake", obj, bones=[{"name": "Upper"}, {"name": "Lower"}]) == {"FINISHED"}
    bpy.ops.ed.undo_push(message="baked")
    obj = bpy.data.objects["Rig"]
    assert obj.animation_data.action.name == "Rig Flight"
    bpy.ops.ed.undo()
    obj = bpy.data.objects["Rig"]
    assert obj.animation_data.action.name == "RigAction"
    assert not obj.pose.bones["Upper"].qflight.is_baked and not obj.pose.bones["Lower"].qflight.is_baked


def test_restore_one_bone_while_another_stays_baked(registered):
    obj = animated_rig(parent=True)
    before = snapshot(obj)
    names = [{"name": "Upper"}, {"name": "Lower"}]
    run("capture_keys", obj, bones=names)
    run("bake", obj, bones=names)
    lower_baked = curve_snapshot([fc for fc in actions.object_fcurves(obj) if "Lower" in fc.data_path])
    assert run("restore_keys", obj, bones=[{"name": "Upper"}]) == {"FINISHED"}
    upper = {k: v for k, v in curve_snapshot(actions.object_fcurves(obj)).items() if "Upper" in k[0]}
    assert upper == {k: v for k, v in before["curves"].items() if "Upper" in k[0]}
    assert curve_snapshot([fc for fc in actions.object_fcurves(obj) if "Lower" in fc.data_path]) == lower_baked
    assert obj.pose.bones["Upper"].rotation_mode == "XYZ"
    assert run("restore_keys", obj, bones=[{"name": "Lower"}]) == {"FINISHED"}
    assert snapshot(obj) == before


def test_active_and_selected_bones_in_pose_mode(registered):
    from bone_rig import select_bones
    obj = animated_rig(parent=True)
    obj.data.bones.active = obj.data.bones["Lower"]
    assert run("capture_keys", obj) == {"FINISHED"}
    assert len(obj.pose.bones["Lower"].qflight.keys) == len(KEY_FRAMES)
    assert len(obj.pose.bones["Upper"].qflight.keys) == 0 and len(obj.qflight.keys) == 0
    select_bones(obj, ["Upper", "Lower"])
    assert run("capture_keys", obj, selected_bones=True) == {"FINISHED"}
    assert run("bake", obj, selected_bones=True) == {"FINISHED"}
    assert obj.pose.bones["Upper"].qflight.is_baked and obj.pose.bones["Lower"].qflight.is_baked
    assert not obj.pose.bones["Other"].qflight.is_baked
    assert run("restore_keys", obj, selected_bones=True) == {"FINISHED"}
    assert obj.animation_data.action.name == "RigAction"


def test_bad_bones_are_one_line_and_change_nothing(registered):
    obj = animated_rig()
    before = snapshot(obj)
    with pytest.raises(RuntimeError, match="'Rig' has no bone 'Nope'"):
        run("capture_keys", obj, bones=[{"name": "Lower"}, {"name": "Nope"}])
    assert len(obj.pose.bones["Lower"].qflight.keys) == 0
    with pytest.raises(RuntimeError, match="'Rig:Lower' has no key poses"):
        run("bake", obj, bones=[{"name": "Lower"}])
    run("capture_keys", obj, bones=[{"name": "Lower"}])
    with pytest.raises(RuntimeError, match="'Rig:Upper' has no key poses"):      # checked before any writes
        run("bake", obj, bones=[{"name": "Lower"}, {"name": "Upper"}])
    assert snapshot(obj) == before
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    with pytest.raises(RuntimeError, match="'Cam' is a camera, not an armature"):
        run("bake", cam, bones=[{"name": "Lower"}])


def test_add_remove_and_jump_to_a_bones_key_pose(registered):
    obj = animated_rig()
    obj.data.bones.active = obj.data.bones["Lower"]
    bpy.context.scene.frame_set(13)
    assert run("add_key", obj) == {"FINISHED"}
    keys = obj.pose.bones["Lower"].qflight.keys
    assert len(keys) == 1 and keys[0].frame == 13 and not obj.qflight.keys
    basis = pose_matrices(obj, ["Lower"], [13.0])["Lower"][0]
    assert angle_deg(np.array([tuple(keys[0].rotation)]), quats_of(basis)).max() < 1e-4   # the bone's own pose
    bpy.context.scene.frame_set(1)
    assert run("jump_to_key", obj) == {"FINISHED"} and bpy.context.scene.frame_current == 13
    assert run("remove_key", obj) == {"FINISHED"} and not keys


def test_several_bones_captured_in_one_pass_equal_one_by_one(registered):
    obj = animated_rig(tilted=True, parent=True)
    names = ["Upper", "Lower", "Other"]
    assert run("capture_keys", obj, bones=[{"name": n} for n in names]) == {"FINISHED"}     # one pass
    together = {n: [(k.frame, tuple(k.rotation), tuple(k.location), k.turn_deg) for k in obj.pose.bones[n].qflight.keys]
                for n in names}
    for n in names:
        assert run("capture_keys", obj, bones=[{"name": n}]) == {"FINISHED"}
        alone = [(k.frame, tuple(k.rotation), tuple(k.location), k.turn_deg) for k in obj.pose.bones[n].qflight.keys]
        assert alone == together[n] and len(alone) == len(KEY_FRAMES)


def test_measure_flight_of_a_bone(registered):
    obj = animated_rig(parent=True)
    obj.data.bones.active = obj.data.bones["Lower"]
    assert run("measure", obj, method="SQUAD", samples_per_frame=8) == {"FINISHED"}
    report = obj.pose.bones["Lower"].qflight.last_report
    assert report.startswith("SQUAD through 5 keys") and not obj.qflight.last_report
    keys = quats_of(pose_matrices(obj, ["Lower"], KEY_FRAMES)["Lower"][0])
    t = times()
    q = oracle(keys, np.array(KEY_FRAMES), t)
    peak = (angle_deg(q[1:], q[:-1]) * SUBFRAMES).max()                 # °/frame of the bone's own turn
    shown = float(report.split("peak ")[1].split("°")[0])
    assert shown == pytest.approx(peak, rel=0.02)


def test_restore_of_one_bone_brings_back_its_curve_modifiers(registered):
    obj = animated_rig(parent=True)
    fc = next(fc for fc in actions.object_fcurves(obj) if fc.data_path == 'pose.bones["Upper"].rotation_euler')
    mod = fc.modifiers.new("NOISE")
    mod.strength, mod.scale, mod.phase = 0.3, 4.0, 2.5
    fc.color_mode, fc.mute = "AUTO_RAINBOW", False

    def described():
        out = []
        for c in actions.object_fcurves(obj):
            if "Upper" in c.data_path:
                out.append((c.data_path, c.array_index, c.color_mode, c.mute, c.hide, c.lock,
                            c.group.name if c.group else None,
                            [(m.type, m.mute, getattr(m, "strength", None), getattr(m, "scale", None),
                              getattr(m, "phase", None)) for m in c.modifiers]))
        return sorted(out)
    before = described()
    names = [{"name": "Upper"}, {"name": "Lower"}]
    run("capture_keys", obj, bones=names)
    run("bake", obj, bones=names)
    assert run("restore_keys", obj, bones=[{"name": "Upper"}]) == {"FINISHED"}      # Lower stays baked
    assert obj.pose.bones["Lower"].qflight.is_baked
    assert described() == before


def test_each_bone_of_a_batch_reports_its_own_error(registered):
    # Bones baked in one step are measured together; each must get its own figure: the largest
    # angle between Blender's own evaluation of its written curves (8 checks a frame) and the
    # test's SQUAD through its key poses.
    obj = animated_rig(parent=True)
    key_bone(obj, "Upper", poses=PARENT_POSES)
    names = [{"name": "Upper"}, {"name": "Lower"}]
    assert run("capture_keys", obj, bones=names) == {"FINISHED"}
    assert run("bake", obj, bones=names, tolerance_deg=0.0) == {"FINISHED"}
    tc = np.arange(KEY_FRAMES[0], KEY_FRAMES[-1] + 1e-9, 1.0 / 8)
    own = {}
    for b in ("Upper", "Lower"):
        pb = obj.pose.bones[b]
        path = f'pose.bones["{b}"].rotation_quaternion'
        curves = sorted((fc for fc in actions.object_fcurves(obj) if fc.data_path == path),
                        key=lambda fc: fc.array_index)
        held = np.array([[fc.evaluate(float(t)) for fc in curves] for t in tc])
        keys = np.array([tuple(p.rotation) for p in pb.qflight.keys])
        own[b] = angle_deg(held, oracle(keys, np.array([p.frame for p in pb.qflight.keys]), tc)).max()
        assert abs(pb.qflight.last_error_deg - own[b]) < 1e-7, (b, pb.qflight.last_error_deg, own[b])
    assert abs(own["Upper"] - own["Lower"]) > 1e-6, own           # a swap would be seen
