"""qflight.bake: values at frames, sparse keys, timing, non-destructive, undo, reopen."""

import json
import os
import subprocess
import sys

import bpy
import numpy as np
import pytest

from addon import core
from addon.blender.animation import actions
from addon.blender.animation import keyframes
from addon.core.paths import interpolate_locations
from addon.samples.flights import gimbal_dive
from flight_scene import curve_snapshot, evaluated_rotations, keyed_camera, run

F32_RAD = 2e-6          # float32 keys: about 1e-7 per component, matrices a little more


@pytest.fixture
def cam(registered):
    cam = keyed_camera()
    assert run("capture_keys", cam) == {"FINISHED"}
    return cam


def baked_curves(obj, path="rotation_quaternion", n=4):
    fcs = {fc.array_index: fc for fc in actions.object_fcurves(obj) if fc.data_path == path}
    assert sorted(fcs) == list(range(n))
    return fcs


@pytest.mark.parametrize("method", list(core.METHODS))
def test_every_frame_matches_the_core(cam, method):
    flight = gimbal_dive()
    assert run("bake", cam, method=method, tolerance_deg=0.0) == {"FINISHED"}      # dense: a key per frame
    frames = np.arange(1, 98.0)
    exact = core.sample(flight.quaternions, flight.frames, frames, method)
    fcs = baked_curves(cam)
    held = np.array([[fcs[i].evaluate(f) for i in range(4)] for f in frames])
    assert np.all(core.angle_between(held, exact) < F32_RAD)
    assert np.all(core.angle_between(evaluated_rotations(cam, frames), exact) < 1e-5)   # the depsgraph
    assert np.all(np.einsum("ij,ij->i", held[1:], held[:-1]) > 0)                          # sign-continuous
    for fc in fcs.values():
        assert len(fc.keyframe_points) == 97
        assert {kp.interpolation for kp in fc.keyframe_points} == {"BEZIER"}
    assert cam.rotation_mode == "QUATERNION"


def test_subframes_for_motion_blur(cam):
    run("bake", cam, subframes=4, tolerance_deg=0.0)                 # dense: a key per sample
    fc = baked_curves(cam)[0]
    assert len(fc.keyframe_points) == 96 * 4 + 1
    assert fc.keyframe_points[1].co[0] == pytest.approx(1.25)


@pytest.mark.parametrize("tol", [0.01, 0.1])
def test_sparse_bake_error_measured_on_blenders_curves(registered, tol, capsys):
    # A smooth layout move: about 0.6° a frame, turning through four poses.
    frames = np.array([1.0, 50.0, 100.0, 150.0])
    quats = core.from_euler(np.radians([(80, 0, 0), (75, 5, 30), (70, 0, 60), (80, -5, 80)]), "XYZ")
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "QUATERNION"
    keyframes.key_property(cam, "rotation_quaternion", frames, quats)
    run("capture_keys", cam)
    assert run("bake", cam, tolerance_deg=tol, subframes=2) == {"FINISHED"}
    t = np.arange(1, 150.01, 0.125)
    exact = core.sample(quats, frames, t, "SQUAD")
    fcs = baked_curves(cam)
    held = np.array([[fcs[i].evaluate(f) for i in range(4)] for f in t])
    err = np.degrees(core.angle_between(held, exact)).max()
    keys = len(fcs[0].keyframe_points)
    with capsys.disabled():
        print(f"\n  sparse bake at {tol}°: {keys} keys for 150 frames, "
              f"Blender-evaluated max error {err:.5f}°")
    assert err <= tol
    assert keys < 150 / 3                                     # far fewer keys than frames
    assert cam.qflight.last_keys == keys
    assert cam.qflight.last_error_deg == pytest.approx(err, abs=1e-4)   # poses captured as float32


def test_sparse_bake_on_a_fast_flight_still_holds_the_tolerance(cam):
    run("bake", cam, tolerance_deg=0.01, subframes=2)
    t = np.arange(1, 97.01, 0.125)
    fcs = baked_curves(cam)
    held = np.array([[fcs[i].evaluate(f) for i in range(4)] for f in t])
    exact = core.sample(gimbal_dive().quaternions, gimbal_dive().frames, t, "SQUAD")
    assert np.degrees(core.angle_between(held, exact)).max() <= 0.01 + 1e-4


def test_constant_speed_timing(cam):
    run("bake", cam, timing="CONSTANT_SPEED")
    frames = np.arange(1, 98.0)
    q = evaluated_rotations(cam, frames)
    speed = np.degrees(core.angle_between(q[:-1], q[1:]))
    assert np.ptp(speed) < 0.01 * speed.mean()
    assert core.angle_between(q[0], gimbal_dive().quaternions[0]) < 1e-5        # same start and end
    assert core.angle_between(q[-1], gimbal_dive().quaternions[-1]) < 1e-5


@pytest.mark.parametrize("mode", ["LINEAR", "SMOOTH"])
def test_location_follows_the_key_locations(cam, mode):
    flight = gimbal_dive()
    run("bake", cam, location_interpolation=mode)
    fcs = baked_curves(cam, "location", 3)
    at_keys = np.array([[fcs[i].evaluate(f) for i in range(3)] for f in flight.frames])
    assert np.allclose(at_keys, flight.locations, atol=1e-5)
    mid = np.array([fcs[i].evaluate(13.0) for i in range(3)])
    linear_mid = (flight.locations[0] + flight.locations[1]) / 2
    assert np.allclose(mid, linear_mid, atol=1e-5) == (mode == "LINEAR")
    # exact at every frame and subframe, with keys at the key poses only
    t = np.arange(1, 97.01, 0.25)
    held = np.array([[fcs[i].evaluate(f) for i in range(3)] for f in t])
    exact = interpolate_locations(flight.locations, flight.frames, t, mode)
    assert np.abs(held - exact).max() < 1e-4
    assert {len(fc.keyframe_points) for fc in fcs.values()} == {len(flight.frames)}


def test_original_kept_restore_exact_rebake_idempotent(cam):
    original = cam.animation_data.action
    before = curve_snapshot(actions.object_fcurves(cam))
    run("bake", cam)
    flight_action = cam.animation_data.action
    assert flight_action != original and flight_action.name == "Cam Flight"
    assert original.use_fake_user and curve_snapshot(actions.action_fcurves(
        original, cam.qflight.original_slot or None)) == before
    first = curve_snapshot(actions.object_fcurves(cam))
    run("bake", cam)
    assert curve_snapshot(actions.object_fcurves(cam)) == first           # same keys, no duplicates
    assert len(actions.object_fcurves(cam)) == 7
    assert run("restore_keys", cam) == {"FINISHED"}
    assert cam.animation_data.action == original and cam.rotation_mode == "XYZ"
    assert curve_snapshot(actions.object_fcurves(cam)) == before
    assert not original.use_fake_user and "Cam Flight" not in bpy.data.actions


def test_other_channels_keep_animating(cam):
    cam.scale = (1, 1, 1)
    cam.keyframe_insert("scale", frame=1)
    cam.scale = (2, 2, 2)
    cam.keyframe_insert("scale", frame=50)
    run("capture_keys", cam)
    run("bake", cam)
    paths = {fc.data_path for fc in actions.object_fcurves(cam)}
    assert paths == {"rotation_quaternion", "location", "scale"}


def test_shared_action_untouched(registered):
    a, b = keyed_camera("A"), keyed_camera("B")
    b.animation_data.action = a.animation_data.action
    if hasattr(a.animation_data, "action_slot"):
        b.animation_data.action_slot = a.animation_data.action_slot
    shared = curve_snapshot(actions.object_fcurves(b))
    run("capture_keys", a)
    run("bake", a)
    assert b.animation_data.action != a.animation_data.action
    assert curve_snapshot(actions.object_fcurves(b)) == shared and b.rotation_mode == "XYZ"


def test_frame_and_selection_unchanged(cam):
    sc = bpy.context.scene
    sc.frame_set(33)
    other = bpy.data.objects.new("Other", None)
    sc.collection.objects.link(other)
    other.select_set(True)
    cam.select_set(False)
    run("bake", cam, tolerance_deg=0.05)
    assert sc.frame_current == 33 and other.select_get() and not cam.select_get()


def test_undo_and_redo(cam):
    bpy.ops.ed.undo_push(message="captured")
    run("bake", cam)
    bpy.ops.ed.undo_push(message="baked")
    bpy.ops.ed.undo()
    cam = bpy.data.objects["Cam"]
    assert cam.animation_data.action.name == "CamAction" and not cam.qflight.is_baked
    assert cam.rotation_mode == "XYZ"
    bpy.ops.ed.redo()
    cam = bpy.data.objects["Cam"]
    assert cam.animation_data.action.name == "Cam Flight" and cam.qflight.is_baked
    run("restore_keys", cam)
    bpy.ops.ed.undo_push(message="restored")
    bpy.ops.ed.undo()
    assert bpy.data.objects["Cam"].qflight.is_baked


_REOPEN = """
import json, sys, bpy
bpy.ops.wm.open_mainfile(filepath=sys.argv[-2])
cam = bpy.data.objects["Cam"]
sc = bpy.context.scene
out = []
for f in range(1, 98):
    sc.frame_set(f)
    out.append(tuple(cam.matrix_world.to_quaternion()))
assert "qflight" not in bpy.types.Object.bl_rna.properties   # the extension is not there
json.dump(out, open(sys.argv[-1], "w"))
"""


def test_saved_file_plays_without_the_extension(cam, tmp_path):
    run("bake", cam, tolerance_deg=0.02)
    here = evaluated_rotations(cam, np.arange(1, 98.0))
    blend, out = str(tmp_path / "flight.blend"), str(tmp_path / "rot.json")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    script = tmp_path / "reopen.py"
    script.write_text(_REOPEN)
    if bpy.app.binary_path:                                  # a real Blender
        cmd = [bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code", "1",
               "--python", str(script), "--", blend, out]
    else:                                                    # the bpy wheel's Python
        cmd = [sys.executable, str(script), blend, out]
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp_path / "fresh_user"))
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    there = np.array(json.load(open(out)))
    assert np.all(core.angle_between(there, here) < 1e-6)
