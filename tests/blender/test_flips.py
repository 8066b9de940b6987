"""Quaternion flips: W, X, Y, Z keys on opposite hemispheres. The flight takes the short way and
says both angles; Fix Quaternion Flips makes the user's own keys continuous by sign alone.
Oracle: the depsgraph's world matrices (mathutils), and the F-curves' own key data."""

import math

import bpy
import numpy as np
import pytest
from mathutils import Quaternion

from addon.blender.animation import actions
from addon.blender.stack.flips import fix_flips
from addon.blender.animation.target import Target
from conftest import run_cli
from fidelity_oracle import angle_deg, assert_said, refused, state, world
from flight_scene import curve_snapshot, run

FRAMES = (1, 25, 49)


def flipped(name="Obj", signs=(1, -1, -1), handles=None):
    """A quaternion-mode object keyed at FRAMES: 57° then 40° apart, the middle key stored negated
    (and so the last one too: only the first segment flips). ``handles``: a handle type for every key
    (default: Blender's Auto Clamped)."""
    obj = bpy.data.objects.new(name, None)
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = "QUATERNION"
    q0 = Quaternion((0.3, 1.0, 0.2), 0.7)
    q1 = Quaternion((0.2, -0.4, 1.0), math.radians(57)) @ q0
    q2 = Quaternion((1.0, 0.3, 0.0), math.radians(40)) @ q1
    for f, q, s in zip(FRAMES, (q0, q1, q2), signs):
        obj.rotation_quaternion = q if s > 0 else -q
        obj.keyframe_insert("rotation_quaternion", frame=f)
    if handles:
        for fc in actions.object_fcurves(obj):
            for i, kp in enumerate(fc.keyframe_points):
                kp.handle_left_type = kp.handle_right_type = handles
                kp.handle_left.y += 0.01 * (i + fc.array_index)     # handles of the user's own making
                kp.handle_right.y -= 0.01 * (i + 1)
    return obj


def travel(obj, a, b, step=0.25):
    """Degrees the object turns from frame a to b, step by step (the depsgraph, mathutils)."""
    qs = [m.to_quaternion() for m in world(obj, np.arange(a, b + 1e-9, step))]
    return sum(angle_deg(p, q) for p, q in zip(qs, qs[1:]))


def quaternion_keys(obj):
    return {k: v for k, v in curve_snapshot(actions.object_fcurves(obj)).items() if k[0] == "rotation_quaternion"}


def test_a_flip_is_flown_the_short_way_and_said(registered, capfd):
    obj = flipped()
    at_keys = world(obj, FRAMES)
    blender = travel(obj, 1, 25)
    apart = angle_deg(at_keys[0].to_quaternion(), at_keys[1].to_quaternion())
    assert round(apart) == 57 and blender > 250                      # Blender's own curves: the long way
    said = (f"quaternion flip between frames 1 and 25: Blender's own curves turn {blender:.0f}°, the flight "
            f"{apart:.0f}° (the short way); Fix Quaternion Flips fixes your keys")
    capfd.readouterr()
    assert run("capture_keys", obj) == {"FINISHED"}
    assert_said(capfd.readouterr().out, [said])
    assert run("bake", obj) == {"FINISHED"}
    assert_said(capfd.readouterr().out, [said])
    assert travel(obj, 1, 25) == pytest.approx(apart, abs=1.0)
    assert max(angle_deg(a.to_quaternion(), b.to_quaternion()) for a, b in zip(world(obj, FRAMES), at_keys)) < 0.01


def test_fix_flips_keeps_every_key_and_takes_blenders_curves_the_short_way(registered, capfd):
    obj = flipped(handles="FREE")
    at_keys = world(obj, FRAMES)
    apart = [angle_deg(a.to_quaternion(), b.to_quaternion()) for a, b in zip(at_keys, at_keys[1:])]
    before = quaternion_keys(obj)
    assert travel(obj, 1, 25) > 250
    bpy.ops.ed.undo_push(message="keyed")
    assert run("fix_flips", obj) == {"FINISHED"}
    bpy.ops.ed.undo_push(message="fixed")
    after = quaternion_keys(obj)
    # every key the same rotation; nothing but the signs of the flipped keys' values and handles changed
    assert max(angle_deg(a.to_quaternion(), b.to_quaternion()) for a, b in zip(world(obj, FRAMES), at_keys)) < 1e-4
    sign = np.array([1.0, -1.0, -1.0])
    for k, (co, hl, hr, interp) in before.items():
        co2, hl2, hr2, interp2 = after[k]
        assert interp2 == interp
        for old, new in ((co, co2), (hl, hl2), (hr, hr2)):
            old, new = np.array(old).reshape(-1, 2), np.array(new).reshape(-1, 2)
            assert np.array_equal(new[:, 0], old[:, 0]) and np.array_equal(new[:, 1], old[:, 1] * sign)
    # Blender's own curves now turn the short way (their own shape: the user's free handles)
    assert travel(obj, 1, 25) < apart[0] + 10 and travel(obj, 25, 49) < apart[1] + 10
    capfd.readouterr()
    assert run("capture_keys", obj) == {"FINISHED"}
    assert_said(capfd.readouterr().out, [])                          # no flip left to warn about
    bpy.ops.ed.undo()
    assert quaternion_keys(bpy.data.objects["Obj"]) == before        # undoable


def test_fixed_automatic_handles_are_blenders_own_for_continuous_keys(registered):
    obj, keyed = flipped(), flipped("Keyed", signs=(1, 1, 1))       # Auto Clamped handles
    assert run("fix_flips", obj) == {"FINISHED"}
    assert quaternion_keys(obj) == quaternion_keys(keyed)
    assert travel(obj, 1, 25) == pytest.approx(travel(keyed, 1, 25), abs=1e-6)
    assert travel(obj, 1, 25) < 60


def test_fix_flips_unmarks_captured_key_poses(registered, capfd):
    obj = flipped()
    assert run("capture_keys", obj) == {"FINISHED"}
    assert [p.flipped for p in obj.qflight.keys] == [False, True, False]
    assert fix_flips(Target(obj)) == [25.0, 49.0]
    assert not any(p.flipped for p in obj.qflight.keys)
    capfd.readouterr()
    assert run("bake", obj) == {"FINISHED"}
    assert_said(capfd.readouterr().out, [])


def test_fix_flips_on_continuous_keys_changes_nothing(registered):
    obj = flipped()
    assert run("fix_flips", obj) == {"FINISHED"}
    fixed = state(obj)
    assert run("fix_flips", obj) == {"FINISHED"}
    assert state(obj) == fixed


def test_fix_flips_refuses_what_it_cannot_fix(registered):
    obj = bpy.data.objects.new("Euler", None)
    bpy.context.scene.collection.objects.link(obj)
    obj.keyframe_insert("rotation_euler", frame=1)
    refused(obj, "fix_flips", "'Euler' has no quaternion keys (rotation_quaternion W, X, Y, Z) to fix")
    obj = flipped("Odd")
    obj.rotation_quaternion = (0.0, 1.0, 0.0, 0.0)
    obj.keyframe_insert("rotation_quaternion", index=2, frame=30)
    refused(obj, "fix_flips", "the W, X, Y, Z keys of 'Odd' are on different frames: "
                              "Fix Quaternion Flips needs every key on all four")


def test_fix_flips_is_in_the_graph_editors_channel_menu(registered):
    draw = bpy.types.GRAPH_MT_channel.draw
    assert any(getattr(f, "__name__", "") == "graph_channel_menu" for f in getattr(draw, "_draw_funcs", []))


def test_cli_fix_flips(registered, tmp_path):
    obj = flipped()
    src, dst = tmp_path / "in.blend", tmp_path / "out.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src))
    before = quaternion_keys(obj)
    done = run_cli(["fix-flips", "--blend", str(src), "--object", "Obj", "--save", str(dst)], tmp_path / "user")
    assert done.returncode == 0, done.stderr
    assert "fixed the quaternion flips of 'Obj': negated the keys at frames 25, 49" in done.stdout + done.stderr
    bpy.ops.wm.open_mainfile(filepath=str(dst))
    after = quaternion_keys(bpy.data.objects["Obj"])
    assert all(np.array_equal(np.array(after[k][0])[1::2], np.array(v[0])[1::2] * [1, -1, -1]) for k, v in before.items())
    bpy.ops.wm.open_mainfile(filepath=str(src))
    assert quaternion_keys(bpy.data.objects["Obj"]) == before           # the input is as it was


def test_fix_flips_refuses_linked_data_and_changes_nothing(registered, tmp_path):
    from fidelity_scenes import linked_object
    obj = linked_object(tmp_path)
    refused(obj, "fix_flips", "'Lib' is linked from a library and cannot be edited: make it local first")


def test_fix_flips_on_a_pose_bone_from_the_cli(tmp_path):
    """`fix-flips --object RIG --bone NAME`: the bone's own W/X/Y/Z keys made continuous; its rotation at
    every key unchanged and Blender's own curves then take the short way; other bones untouched."""
    from bone_rig import pose_matrices, quats_of, rig
    arm = rig()
    pb = arm.pose.bones["Upper"]
    pb.rotation_mode = "QUATERNION"
    q0 = Quaternion((0.3, 1.0, 0.2), 0.7)
    q1 = Quaternion((0.2, -0.4, 1.0), math.radians(57)) @ q0
    for f, q in zip((1, 25), (q0, -q1)):                          # the second key stored on the far side
        pb.rotation_quaternion = q
        pb.keyframe_insert("rotation_quaternion", frame=f)
    other = arm.pose.bones["Other"]
    other.rotation_quaternion = Quaternion((0, 0, 1), 0.4)
    other.keyframe_insert("rotation_quaternion", frame=1)
    bpy.ops.object.mode_set(mode="OBJECT")
    src, out = str(tmp_path / "rig.blend"), str(tmp_path / "fixed.blend")
    bpy.ops.wm.save_as_mainfile(filepath=src, copy=True)
    t = np.arange(1, 25.01, 0.25)

    def bone_steps():
        q = quats_of(pose_matrices(bpy.data.objects["Rig"], ["Upper"], t)["Upper"][0])
        return np.degrees([Quaternion(a).rotation_difference(Quaternion(b)).angle for a, b in zip(q, q[1:])])
    before_steps, before_keys = bone_steps().sum(), quats_of(pose_matrices(arm, ["Upper"], [1, 25])["Upper"][0])
    assert before_steps > 250                                      # Blender's own curves: the long way
    r = run_cli(["fix-flips", "--blend", src, "--object", "Rig", "--bone", "Upper", "--save", out], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "fixed the quaternion flips of 'Rig' bone 'Upper': negated the key at frame 25" in r.stderr
    bpy.ops.wm.open_mainfile(filepath=out)
    arm = bpy.data.objects["Rig"]
    after_keys = quats_of(pose_matrices(arm, ["Upper"], [1, 25])["Upper"][0])
    assert all(Quaternion(a).rotation_difference(Quaternion(b)).angle < 1e-5 for a, b in zip(before_keys, after_keys))
    assert bone_steps().sum() == pytest.approx(57, abs=1.0)        # now the short way
    assert tuple(arm.pose.bones["Other"].rotation_quaternion) == pytest.approx(tuple(Quaternion((0, 0, 1), 0.4)))


# Dot products of the stored neighbouring keys (float32), from poses near 0° apart (-0.999: stored on the far
# side) to near 180° (a dot just below 0), down to float32's smallest normal and subnormal numbers and the
# smallest product of two float32 keys (subnormal²), and unflipped ones just above 0 (and exactly 0: 180°
# either way, so negating shortens nothing).
TINY, SUBNORMAL = float(np.finfo(np.float32).tiny), float(np.float32(1e-45))
FLIPPED = (-0.999, -0.9, -0.5, -0.1, -1e-3, -1e-6, -TINY, -SUBNORMAL, -SUBNORMAL ** 2)
UNFLIPPED = (0.0, SUBNORMAL ** 2, SUBNORMAL, TINY, 1e-6, 1e-3, 0.5)


def apart_by(dot, name="Dot"):
    """Keys at FRAMES: q0, q1 with q0·q1 = ``dot`` as stored, and q2 40° on from q1 (stored on its side)."""
    if abs(dot) == SUBNORMAL ** 2:                                   # W the only overlap, subnormal in both
        q0, q1 = np.array([SUBNORMAL, 0.6, 0.8, 0.0]), np.array([math.copysign(SUBNORMAL, dot), 0.0, 0.0, 1.0])
    else:                                                            # q1 = dot·q0 + sin·p, p ⟂ q0
        q0 = np.array([0.8, 0.6, 0.0, 0.0])
        q1 = dot * q0 + math.sqrt(1.0 - dot * dot) * np.array([0.0, 0.0, 0.6, 0.8])
    q2 = Quaternion(q1) @ Quaternion((1.0, 0.3, 0.0), math.radians(40))
    obj = bpy.data.objects.new(name, None)
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = "QUATERNION"
    for f, q in zip(FRAMES, (q0, q1, q2)):
        obj.rotation_quaternion = tuple(q)
        obj.keyframe_insert("rotation_quaternion", frame=f)
    return obj


def stored_dots(obj):
    """Dot products of neighbouring stored keys (numpy, float64 of the float32 key values)."""
    keys = quaternion_keys(obj)
    q = np.array([np.array(keys[("rotation_quaternion", i)][0], dtype=np.float32)[1::2] for i in range(4)],
                 dtype=np.float64).T
    return np.einsum("ij,ij->i", q[1:], q[:-1])


@pytest.mark.parametrize("dot", FLIPPED + UNFLIPPED)
def test_fix_flips_finds_every_flip_from_near_0_to_near_180_degrees_and_only_those(registered, capfd, dot):
    obj = apart_by(dot)
    before, at_keys = quaternion_keys(obj), world(obj, FRAMES)
    stored = stored_dots(obj)
    assert np.sign(stored[0]) == np.sign(dot) and abs(stored[0] - dot) <= 1e-6 * abs(dot) + 1e-44
    assert stored[1] > 0.9                                           # the second segment: continuous
    apart = [angle_deg(a.to_quaternion(), b.to_quaternion()) for a, b in zip(at_keys, at_keys[1:])]
    assert apart[0] == pytest.approx(math.degrees(2 * math.acos(min(abs(dot), 1.0))), abs=1e-2)
    if dot <= -0.1:                                                  # Blender's own curves: the long way
        assert travel(obj, 1, 25) > 360 - apart[0] - 5
    capfd.readouterr()
    assert run("fix_flips", obj) == {"FINISHED"}
    said = capfd.readouterr().out
    assert max(angle_deg(a.to_quaternion(), b.to_quaternion()) for a, b in zip(world(obj, FRAMES), at_keys)) < 1e-4
    if dot < 0:
        assert "negated the keys at frames 25, 49" in said
        assert (stored_dots(obj) > 0).all()
    else:
        assert "'Dot' has no quaternion flips: its keys were already continuous" in said
        assert quaternion_keys(obj) == before
        assert (stored_dots(obj) >= 0).all()
    assert travel(obj, 1, 25) < apart[0] + 10 and travel(obj, 25, 49) < apart[1] + 10    # the short way
