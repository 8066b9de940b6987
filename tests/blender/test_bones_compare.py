"""Compare a pose bone: twins are copies of the armature (with what it carries) that differ only in
the bone's interpolation; the figures, the export and the CLI's ``compare --bone``.

Oracle: the depsgraph's pose matrices (mathutils) and the test's own numpy SQUAD (bone_rig.py)."""

import json

import bpy
import numpy as np
import pytest
from mathutils import Euler, Matrix

from addon.blender.animation.twin_marks import COLLECTION
from bone_rig import KEY_FRAMES, PARENT_POSES, angle_deg, key_bone, oracle, pose_matrices, quats_of, rig
from conftest import run_cli
from flight_scene import run

KINDS = ("Euler", "Quaternion", "SLERP", "SQUAD")


@pytest.fixture
def compared(registered):
    obj = rig()
    key_bone(obj, "Lower")
    key_bone(obj, "Upper", poses=PARENT_POSES, mode="XYZ")
    key_bone(obj, "Other", poses=PARENT_POSES[::-1])
    child = bpy.data.objects.new("Lamp", None)
    bpy.context.scene.collection.objects.link(child)
    child.parent, child.parent_type, child.parent_bone = obj, "BONE", "Lower"
    names = [{"name": "Lower"}]
    assert run("capture_keys", obj, bones=names) == {"FINISHED"}
    assert run("compare", obj, bones=names) == {"FINISHED"}
    return obj


def test_bone_twins_are_rig_copies_equal_at_the_keys(compared):
    obj = compared
    coll = bpy.data.collections[COLLECTION]
    twins = {k: coll.objects[f"Rig:Lower {k}"] for k in KINDS}
    assert {o.name for o in coll.objects} == {o.name for o in twins.values()} | {f"Lamp Rig:Lower {k}" for k in KINDS}
    source = pose_matrices(obj, ["Root", "Upper", "Lower", "Other"], KEY_FRAMES)
    frames = np.arange(1, 50)
    others = pose_matrices(obj, ["Root", "Upper", "Other"], frames)
    keys = quats_of(source["Lower"][0])
    t = np.arange(1, 49.001, 0.25)
    for kind, twin in twins.items():
        assert twin.hide_render and twin.type == "ARMATURE"
        at_keys = pose_matrices(twin, ["Lower"], KEY_FRAMES)["Lower"]
        assert np.abs(at_keys[2] - source["Lower"][2]).max() < 1e-4, kind          # world pose at the keys
        got = pose_matrices(twin, ["Root", "Upper", "Other"], frames)
        for b in got:                                                             # every other bone as the user's
            assert np.abs(got[b][0] - others[b][0]).max() < 1e-6, (kind, b)
        lamp = bpy.data.objects[f"Lamp Rig:Lower {kind}"]
        assert lamp.parent == twin and lamp.parent_bone == "Lower"
    squad = quats_of(pose_matrices(twins["SQUAD"], ["Lower"], t)["Lower"][0])
    assert angle_deg(squad, oracle(keys, np.array(KEY_FRAMES), t)).max() < 0.01
    slerp = quats_of(pose_matrices(twins["SLERP"], ["Lower"], t)["Lower"][0])            # between keys too
    assert angle_deg(slerp, oracle(keys, np.array(KEY_FRAMES), t, "SLERP")).max() < 0.01
    assert angle_deg(slerp, squad).max() > 0.5                                          # the two differ here
    own = quats_of(pose_matrices(obj, ["Lower"], t)["Lower"][0])          # the user's own W/X/Y/Z curves ...
    native = quats_of(pose_matrices(twins["Quaternion"], ["Lower"], t)["Lower"][0])
    assert angle_deg(native, own).max() < 1e-4                            # ... are the Quaternion twin's
    doc = json.loads(obj.pose.bones["Lower"].qflight.comparison)
    assert list(doc["twins"]) == ["EULER", "QUATERNION", "SLERP", "SQUAD"]
    assert doc["twins"]["SQUAD"]["verdict"].startswith("SQUAD:")
    assert run("remove_comparison", obj) == {"FINISHED"}
    assert COLLECTION not in bpy.data.collections
    assert not [a for a in bpy.data.actions if a.get("qflight_twin_action")]


def test_export_metrics_of_a_bone(compared, tmp_path):
    path = tmp_path / "m" / "bone.json"
    assert run("export_metrics", compared, bones=[{"name": "Lower"}], filepath=str(path)) == {"FINISHED"}
    doc = json.loads(path.read_text())
    assert set(doc["twins"]) == {"EULER", "QUATERNION", "SLERP", "SQUAD"}
    assert (tmp_path / "m" / "bone_speed.png").exists()


def test_cli_compare_takes_exactly_one_bone(tmp_path):
    user = tmp_path / "user"
    arm = tmp_path / "arm.blend"
    assert run_cli(["samples", "build", "shoulder_swing", "--output", str(arm)], user).returncode == 0
    r = run_cli(["compare", "--blend", str(arm), "--object", "Rig", "--bone", "UpperArm", "--bone", "Forearm"], user)
    assert r.returncode == 2 and r.stderr.strip() == \
        "qflight compare: error: --bone is given 2 times: compare works on one bone; give --bone once"
    r = run_cli(["compare", "--blend", str(arm), "--object", "Rig"], user)
    assert r.returncode == 1 and r.stderr.strip().splitlines()[-1] == "qflight compare: error: --object 'Rig': " \
        "is an armature; compare its bones with --bone NAME (animated: UpperArm)"
    out = tmp_path / "cmp.blend"
    r = run_cli(["compare", "--blend", str(arm), "--object", "Rig", "--bone", "UpperArm",
                 "--metrics", str(tmp_path / "metrics.json"), "--save", str(out)], user)
    assert r.returncode == 0, r.stderr
    verdicts = r.stdout.strip().splitlines()[-4:]
    assert [v.split(":")[0] for v in verdicts] == ["Euler", "Quaternion", "SLERP", "SQUAD"]
    assert "|q| shrinks to 0.80" in verdicts[1]
    assert json.loads((tmp_path / "metrics.json").read_text())["twins"]["SQUAD"]


def test_remove_comparison_of_the_active_bone(compared):
    compared.data.bones.active = compared.data.bones["Lower"]
    assert run("remove_comparison", compared, only_active=True) == {"FINISHED"}
    assert COLLECTION not in bpy.data.collections


def test_a_bone_spun_twice_bakes_and_compares_as_two_spins(registered):
    """A bone keyed in Euler at 0°, 360°, 720° about its own Z: the bake and Compare's SLERP and SQUAD
    twin rigs turn the bone 720° (the key poses carry the turns into the twins), measured here on the
    depsgraph's pose matrices, step by step."""
    obj = rig()
    pb = obj.pose.bones["Other"]
    pb.rotation_mode = "XYZ"
    for f, deg in ((1, 0), (25, 360), (49, 720)):
        pb.rotation_euler = (0.0, 0.0, np.radians(deg))
        pb.keyframe_insert("rotation_euler", frame=f)
    names = [{"name": "Other"}]
    t = np.arange(1, 49.001, 0.5)

    def travel(o):
        q = quats_of(pose_matrices(o, ["Other"], t)["Other"][0])
        return angle_deg(q[:-1], q[1:]).sum()
    assert travel(obj) == pytest.approx(720, abs=1)                # Blender's own Euler curves: two spins
    assert run("capture_keys", obj, bones=names) == {"FINISHED"}
    assert run("compare", obj, bones=names) == {"FINISHED"}
    coll = bpy.data.collections[COLLECTION]
    for kind in ("SLERP", "SQUAD"):
        assert travel(coll.objects[f"Rig:Other {kind}"]) == pytest.approx(720, abs=1), kind
    assert run("bake", obj, bones=names) == {"FINISHED"}
    assert travel(obj) == pytest.approx(720, abs=1)


def test_gimbal_frames_are_counted_on_each_twins_own_channels(registered, tmp_path):
    # A bone with a tilted rest orientation, keyed in Euler XYZ through the lock in its own
    # channels: every twin's gimbal frames are those of the rotation its channels hold (the
    # depsgraph's matrix_basis, in XYZ), which its world rotation does not show.
    obj = rig(tilted=True)
    degrees = [(0, 60, 0), (20, 85, 10), (0, 89, 30), (-10, 80, 0), (0, 60, -20)]
    key_bone(obj, "Lower", poses=[Euler([np.radians(a) for a in e], "XYZ").to_quaternion() for e in degrees],
             mode="XYZ")
    names = [{"name": "Lower"}]
    assert run("capture_keys", obj, bones=names) == {"FINISHED"}
    assert run("compare", obj, bones=names) == {"FINISHED"}
    path = tmp_path / "m.json"
    assert run("export_metrics", obj, bones=names, filepath=str(path)) == {"FINISHED"}
    doc = json.loads(path.read_text())
    assert doc["euler_order"] == "XYZ"
    spf, margin = doc["samples_per_frame"], doc["gimbal_margin_deg"]
    t = np.arange(KEY_FRAMES[0], KEY_FRAMES[-1] + 1e-9, 1.0 / spf)
    coll = bpy.data.collections[COLLECTION]

    def frames_near_lock(mats):
        middle = np.array([m.to_euler("XYZ").y for m in mats])
        off = np.abs(90.0 - np.abs(np.degrees(np.mod(middle + np.pi, 2 * np.pi) - np.pi)))
        return sorted({float(np.round(f)) for f in t[off <= margin]})
    counted = {}
    for kind in KINDS:
        basis, _, world = pose_matrices(coll.objects[f"Rig:Lower {kind}"], ["Lower"], t)["Lower"]
        own = frames_near_lock([Matrix(m.tolist()).to_3x3() for m in basis])
        seen = frames_near_lock([Matrix(m.tolist()).to_3x3().normalized() for m in world])
        counted[kind] = own
        assert doc["twins"][kind.upper()]["gimbal_frames"] == own, kind
        assert own != seen, kind                                  # the world rotation would tell another story
    assert counted["Euler"] and counted["SQUAD"]
