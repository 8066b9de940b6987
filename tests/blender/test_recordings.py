"""A real recording (issue 27): the CMU mocap clip in sample_scenes/, imported with Blender's own BVH
importer, captured and baked bone by bone and rig-wide (``bake --all-bones``), each message said once."""

import os
import re

import addon_utils
import bpy
import numpy as np
import pytest

from conftest import ROOT, run_cli

CLIP = os.path.join(ROOT, "sample_scenes", "cmu_131_03_hop.bvh")
RIG = "cmu_131_03_hop"


def import_clip():
    addon_utils.enable("io_anim_bvh", default_set=False)
    bpy.ops.import_anim.bvh(filepath=CLIP, update_scene_fps=True, update_scene_duration=True)
    return bpy.context.view_layer.objects.active


@pytest.fixture(scope="module")
def hop_blend(tmp_path_factory):
    path = tmp_path_factory.mktemp("hop") / "hop.blend"
    bpy.ops.wm.read_homefile(use_empty=True)
    import_clip()
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    return path


def test_the_clip_imports_with_blenders_importer():
    rig = import_clip()
    assert rig.type == "ARMATURE" and rig.name == RIG and len(rig.pose.bones) == 31
    assert round(bpy.context.scene.render.fps / bpy.context.scene.render.fps_base) == 120
    from addon.blender.animation.bone_target import animated_bones
    assert len(animated_bones(rig)) == 31
    with open(os.path.join(ROOT, "sample_scenes", "cmu_131_03_hop.txt")) as f:
        said = f.read()
    assert "c9072174fe89e0bf9776a092179b464ea39975e5" in said and "mocap.cs.cmu.edu" in said


def test_every_frame_key_poses_skip_the_fit_and_keep_every_pose(registered, monkeypatch):
    """A key pose at every frame: the default tolerance keys what tolerance 0 keys, without the fit."""
    from addon.blender.animation.bone_target import BoneTarget
    from addon.blender.bake import rotation_keys
    from addon.blender.operations import bake as bake_op, capture as capture_op, restore as restore_op
    rig = import_clip()
    bones = [BoneTarget(rig, n) for n in ("LeftKnee", "RightWrist")]
    assert not capture_op.op(bones).refused

    def written():
        return [np.array([[tuple(kp.co) for kp in fc.keyframe_points] for fc in t.curves()
                          if fc.data_path.endswith("rotation_quaternion")]) for t in bones]
    dense = bake_op.op(bones, overrides={"tolerance_deg": 0.0})
    dense_keys = written()
    restore_op.op(bones)

    def no_fit(*a, **kw):
        raise AssertionError("the sparse fit ran where every candidate is a key pose")
    monkeypatch.setattr(rotation_keys, "fit_keys", no_fit)
    baked = bake_op.op(bones)                                   # the bones' own (default) tolerance
    assert not baked.refused, baked.refusal.sentence
    for r, d, ours, theirs in zip(baked.results, dense.results, written(), dense_keys):
        assert r.rotation_keys == len(bones[0].settings.keys) == 1102
        assert r.max_error_deg == pytest.approx(d.max_error_deg, abs=1e-6) and r.max_error_deg > 0
        assert np.array_equal(ours, theirs)


def _warnings(stderr):
    return [line for line in stderr.splitlines() if line.startswith("qflight: warning:")]


def test_bake_all_bones_in_one_step_each_message_once(hop_blend, tmp_path):
    saved = tmp_path / "baked.blend"
    out = run_cli(["bake", "--blend", str(hop_blend), "--object", RIG, "--all-bones", "--save", str(saved)],
                  tmp_path / "cli_user")
    assert out.returncode == 0, out.stderr
    baked = [line for line in out.stdout.splitlines() if line.startswith("baked ")]
    assert len(baked) == 31 and all(": 1102 rotation keys" in line for line in baked), baked[:3]
    progress = [line for line in out.stderr.splitlines() if re.match(r"qflight: \[\d+/31\] ", line)]
    assert progress[0] == f"qflight: [1/31] baking 31 bones: {RIG}:Hips"
    assert progress[-1] == "qflight: [31/31] baked 31 bones" and len(progress) == 32
    warned = _warnings(out.stderr)
    assert warned and len(warned) == len(set(warned)), "a warning said twice"
    assert all(line.startswith(f"qflight: warning: '{RIG}:") for line in warned), \
        [w for w in warned if not w.startswith(f"qflight: warning: '{RIG}:")]
    far = [w for w in warned if "Blender plays the keys up to" in w]
    assert far and all(w.endswith("more Subframes (now 1) keep it closer") for w in far), far
    assert saved.exists()


def test_all_bones_refusals(hop_blend, tmp_path):
    both = run_cli(["bake", "--blend", str(hop_blend), "--object", RIG, "--all-bones", "--bone", "Hips"],
                   tmp_path / "cli_user")
    assert both.returncode == 2 and both.stderr.strip().splitlines()[-1] == \
        "qflight bake: error: --all-bones bakes every animated bone: give it or --bone NAME, not both"
    built = tmp_path / "orbit.blend"
    assert run_cli(["samples", "build", "orbit", "--output", str(built)], tmp_path / "cli_user").returncode == 0
    camera = run_cli(["bake", "--blend", str(built), "--all-bones"], tmp_path / "cli_user")
    assert camera.returncode == 1 and camera.stderr.strip().splitlines()[-1] == (
        "qflight bake: error: --all-bones: 'Camera' is a camera, not an armature; give --object ARMATURE, "
        "or leave out --all-bones to bake the object itself")


def test_smooth_without_a_tolerance_says_nothing_of_it(hop_blend, tmp_path):
    out = run_cli(["bake", "--blend", str(hop_blend), "--object", RIG, "--bone", "LeftKnee", "--bone", "Head",
                   "--smooth", "1"], tmp_path / "cli_user")
    assert out.returncode == 0, out.stderr
    assert not [w for w in _warnings(out.stderr) if "Tolerance" in w]


def test_restore_named_bones_in_object_mode(registered):
    """``qflight.restore_keys(bones=[...])`` in Object Mode, as Capture and Bake take them."""
    rig = import_clip()
    bpy.ops.object.mode_set(mode="OBJECT")
    names = [{"name": "LeftKnee"}, {"name": "Head"}]
    with bpy.context.temp_override(active_object=rig, object=rig, selected_objects=[rig]):
        assert bpy.ops.qflight.capture_keys(bones=names) == {"FINISHED"}
        assert bpy.ops.qflight.bake(bones=names, tolerance_deg=0.0) == {"FINISHED"}
        assert all(rig.pose.bones[b["name"]].qflight.is_baked for b in names)
        assert bpy.ops.qflight.restore_keys.poll()
        assert bpy.ops.qflight.restore_keys(bones=names) == {"FINISHED"}
    assert not any(pb.qflight.is_baked for pb in rig.pose.bones)
