"""The rig samples (a character's shoulder, a camera crane) and the CLI's ``--bone``.

Oracle: the depsgraph's pose matrices and world matrices (mathutils), the test's own numpy
SQUAD (bone_rig.py) through the key poses the depsgraph gave before the bake."""

import bpy
import numpy as np
import pytest

from addon.samples.scenes import build_sample
from bone_rig import angle_deg, key_frames_of, oracle, pose_matrices, quats_of, world_quats
from conftest import run_cli
from flight_scene import run


def bone_curves_norm(rig, bone, times):
    """|q| of Blender's own four W/X/Y/Z curves of ``bone`` at ``times`` (before it normalizes)."""
    from addon.blender.animation.actions import object_fcurves
    path = f'pose.bones["{bone}"].rotation_quaternion'
    fcs = {fc.array_index: fc for fc in object_fcurves(rig) if fc.data_path == path}
    return np.linalg.norm([[fcs[i].evaluate(t) for i in range(4)] for t in times], axis=1)


def test_shoulder_swing_dips_in_blender_and_follows_squad_baked(registered):
    scene, rig = build_sample("shoulder_swing", bpy.context.scene)
    pb = rig.pose.bones["UpperArm"]
    frames = np.array([k.frame for k in pb.qflight.keys])
    assert len(frames) == 5 and pb.rotation_mode == "QUATERNION"
    t = np.arange(frames[0], frames[-1] + 1e-9, 1 / 8)
    assert bone_curves_norm(rig, "UpperArm", t).min() < 0.81         # Blender's curves cut across: a dip
    keys = quats_of(pose_matrices(rig, ["UpperArm"], frames)["UpperArm"][0])
    steps = angle_deg(keys[1:], keys[:-1])
    assert steps.max() == pytest.approx(170.0, abs=0.5)
    native = quats_of(pose_matrices(rig, ["UpperArm"], t)["UpperArm"][0])
    assert angle_deg(native, oracle(keys, frames, t)).max() > 5        # Blender's own turn is visibly off
    others = pose_matrices(rig, ["Torso", "Forearm"], np.arange(-1, 84))
    assert run("bake", rig, bones=[{"name": "UpperArm"}], tolerance_deg=0.0) == {"FINISHED"}
    baked = quats_of(pose_matrices(rig, ["UpperArm"], t)["UpperArm"][0])
    assert angle_deg(baked, oracle(keys, frames, t)).max() < 0.01
    after = pose_matrices(rig, ["Torso", "Forearm"], np.arange(-1, 84))
    for b in others:
        assert np.abs(after[b][0] - others[b][0]).max() < 1e-6


def test_arm_wave_bakes_its_two_bones_in_one_step_through_the_cli(registered, tmp_path):
    # Two keyed bones: Blender's own curves of the elbow dip in |q|; one CLI bake of both keeps
    # each bone's key poses (the depsgraph's, before), follows SQUAD through them, keeps |q| = 1
    # and leaves the torso as it was.
    user = tmp_path / "user"
    arm, out = tmp_path / "wave.blend", tmp_path / "baked.blend"
    assert run_cli(["samples", "build", "arm_wave", "--output", str(arm)], user).returncode == 0
    bpy.ops.wm.open_mainfile(filepath=str(arm))
    rig = bpy.data.objects["Rig"]
    frames = np.array([k.frame for k in rig.pose.bones["Forearm"].qflight.keys])
    assert len(frames) == 5 and len(rig.pose.bones["UpperArm"].qflight.keys) == 5
    t = np.arange(frames[0], frames[-1] + 1e-9, 1 / 8)
    assert bone_curves_norm(rig, "Forearm", t).min() < 0.85
    bones = ["UpperArm", "Forearm"]
    keys = {b: quats_of(m[0]) for b, m in pose_matrices(rig, bones, frames).items()}
    torso = pose_matrices(rig, ["Torso"], np.arange(-1, 100))["Torso"][0]
    r = run_cli(["bake", "--blend", str(arm), "--object", "Rig", "--bone", "UpperArm", "--bone", "Forearm",
                 "--tolerance", "0", "--save", str(out)], user)
    assert r.returncode == 0, r.stderr
    assert [line.split(":")[0] for line in r.stdout.splitlines()] == ["baked 'Rig' bone 'UpperArm'",
                                                                      "baked 'Rig' bone 'Forearm'"]
    bpy.ops.wm.open_mainfile(filepath=str(out))
    rig = bpy.data.objects["Rig"]
    baked = {b: quats_of(m[0]) for b, m in pose_matrices(rig, bones, t).items()}
    for b in bones:
        assert angle_deg(baked[b], oracle(keys[b], frames, t)).max() < 0.01, b
        assert np.abs(bone_curves_norm(rig, b, t) - 1).max() < 1e-3, b
    after = pose_matrices(rig, ["Torso"], np.arange(-1, 100))["Torso"][0]
    assert np.abs(after - torso).max() < 1e-6


def test_camera_crane_bakes_the_arm_from_the_camera(registered):
    scene, cam = build_sample("camera_crane", bpy.context.scene)
    rig = cam.parent
    assert cam.type == "CAMERA" and scene.camera == cam and cam.parent_type == "BONE"
    frames = np.array([k.frame for k in rig.pose.bones["Arm"].qflight.keys])
    assert len(frames) == 5
    keys = world_quats(cam, frames)
    t = np.arange(frames[0], frames[-1] + 1e-9, 1 / 8)
    assert run("bake", cam, tolerance_deg=0.0) == {"FINISHED"}
    assert rig.pose.bones["Arm"].qflight.is_baked
    assert angle_deg(world_quats(cam, t), oracle(keys, frames, t)).max() < 0.01


def test_samples_list_and_the_cli_bone_options(tmp_path):
    user = tmp_path / "user"
    listed = run_cli(["samples", "list"], user)
    names = [line.split()[0] for line in listed.stdout.splitlines()]
    assert names[-3:] == ["shoulder_swing", "arm_wave", "camera_crane"]
    arm = tmp_path / "arm.blend"
    assert run_cli(["samples", "build", "shoulder_swing", "--output", str(arm)], user).returncode == 0
    before = arm.read_bytes()
    bpy.ops.wm.open_mainfile(filepath=str(arm))                  # what the depsgraph gives before any bake
    frames = key_frames_of(bpy.data.objects["Rig"], "UpperArm")
    t = np.arange(frames[0], frames[-1] + 1e-9, 1 / 4)
    keys = quats_of(pose_matrices(bpy.data.objects["Rig"], ["UpperArm"], frames)["UpperArm"][0])
    everywhere = np.arange(frames[0] - 2, frames[-1] + 3)
    others = pose_matrices(bpy.data.objects["Rig"], ["Torso", "Forearm"], everywhere)

    def refused(args, line):
        r = run_cli(["bake", "--blend", str(arm), *args], user)
        last = r.stderr.strip().splitlines()[-1]
        assert r.returncode == 1 and last == f"qflight bake: error: {line}" and len(line) <= 200, r.stderr
        assert arm.read_bytes() == before
    refused(["--object", "Rig"], "--object 'Rig': is an armature; bake its bones with --bone NAME (animated: UpperArm)")
    bones = ", ".join(repr(pb.name) for pb in bpy.data.objects["Rig"].pose.bones)
    refused(["--object", "Rig", "--bone", "Elbow"], f"--bone 'Elbow': 'Rig' has no such bone; accepted: {bones}")
    refused(["--object", "Rig", "--bone", "upperarm"],
            "--bone 'upperarm': 'Rig' has no such bone; did you mean 'UpperArm'? (2 other bones)")
    refused(["--object", "Camera", "--bone", "UpperArm"], "--bone 'UpperArm': 'Camera' is a camera, not an "
            "armature; --bone names a bone of --object ARMATURE")
    crane = tmp_path / "crane.blend"                          # a camera that rides a bone: the hint says so
    assert run_cli(["samples", "build", "camera_crane", "--output", str(crane)], user).returncode == 0
    r = run_cli(["bake", "--blend", str(crane), "--object", "Camera", "--bone", "Arm"], user)
    assert r.returncode == 1 and r.stderr.strip().splitlines()[-1] == (
        "qflight bake: error: --bone 'Arm': 'Camera' is a camera, not an armature; it rides bone 'Arm' of 'Rig': "
        "leave out --bone, or give --object 'Rig'"), r.stderr
    out = tmp_path / "baked.blend"
    r = run_cli(["bake", "--blend", str(arm), "--object", "Rig", "--bone", "UpperArm", "--bone", "Forearm",
                 "--tolerance", "0", "--save", str(out)], user)
    assert r.returncode == 1 and r.stderr.strip().splitlines()[-1] == (
        "qflight bake: error: --bone 'Forearm': 'Rig' keys no rotation or location of it (animated: UpperArm)"), r.stderr
    assert not out.exists()
    r = run_cli(["bake", "--blend", str(arm), "--object", "Rig", "--bone", "UpperArm", "--save", str(out)], user)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("baked 'Rig' bone 'UpperArm': ") and "qflight: baked" not in r.stderr, r.stderr
    bpy.ops.wm.open_mainfile(filepath=str(out))
    rig = bpy.data.objects["Rig"]
    assert rig.animation_data.action.name == "Rig Flight"
    assert rig.pose.bones["UpperArm"].rotation_mode == "QUATERNION"
    # the baked bone's own pose: the key poses at the key times, the test's SQUAD between them
    # (within the default tolerance, 0.01°); every other bone as before, at every frame
    assert len(frames) == 5
    at_keys = quats_of(pose_matrices(rig, ["UpperArm"], frames)["UpperArm"][0])
    assert angle_deg(at_keys, keys).max() < 0.01 + 1e-4
    baked = quats_of(pose_matrices(rig, ["UpperArm"], t)["UpperArm"][0])
    assert angle_deg(baked, oracle(keys, frames, t)).max() < 0.01 + 1e-4
    assert angle_deg(baked, oracle(keys, frames, t, "SLERP")).max() > 1              # SQUAD, not SLERP
    after = pose_matrices(rig, ["Torso", "Forearm"], everywhere)
    for b in after:
        assert np.abs(after[b][0] - others[b][0]).max() < 1e-6, b


def test_keys_at_every_sample_that_cannot_follow_the_curve_are_said_per_bone(registered, capfd):
    # Constant Speed re-times arm_wave's SQUAD through the elbow's near-reversal at frame 49 at full
    # speed: keys on every frame cannot follow it (Tolerance 0 promises 0.01°). The bake says so,
    # naming each bone with the figure it reports; with 8 subframes a frame it is within the bound.
    scene, rig = build_sample("arm_wave", bpy.context.scene)
    bones = [{"name": "UpperArm"}, {"name": "Forearm"}]
    for subframes, said in ((1, True), (8, False)):
        capfd.readouterr()
        assert run("bake", rig, bones=bones, tolerance_deg=0.0, timing="CONSTANT_SPEED", subframes=subframes) == {
            "FINISHED"}
        out = capfd.readouterr().out
        for b in ("UpperArm", "Forearm"):
            error = rig.pose.bones[b].qflight.last_error_deg
            line = f"Warning: 'Rig:{b}': Blender plays the keys up to {error:.4f}° off the exact curve"
            assert (line in out) == said == (error > 0.01), (b, error, out)


def test_fix_flips_takes_several_bones(tmp_path):
    user = tmp_path / "user"
    arm = tmp_path / "wave.blend"
    assert run_cli(["samples", "build", "arm_wave", "--output", str(arm)], user).returncode == 0
    r = run_cli(["fix-flips", "--blend", str(arm), "--object", "Rig", "--bone", "UpperArm", "--bone", "Forearm"], user)
    assert r.returncode == 0, r.stderr
    assert "'Rig' bone 'UpperArm' has no quaternion flips" in r.stderr
    assert "'Rig' bone 'Forearm' has no quaternion flips" in r.stderr
