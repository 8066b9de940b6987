"""The comparison clip and the report of a pose bone, from the CLI: each twin rig seen from the
scene camera, the user's own rig hidden in every panel; a camera on a bone seen from each twin's
camera copy. Oracle: the rendered panel images (pixels) and the files written; the twins' poses
in the file `compare` saved against the test's own numpy SLERP and SQUAD (bone_rig.py) through
the key poses the depsgraph gives for the user's rig."""

import json

import bpy
import numpy as np

from bone_rig import angle_deg, key_frames_of, oracle, pose_matrices, quats_of, world_quats
from clip_frames import pixels
from conftest import run_cli


def test_bone_clip_and_report(tmp_path):
    user = tmp_path / "user"
    arm, cmp = tmp_path / "arm.blend", tmp_path / "cmp.blend"
    assert run_cli(["samples", "build", "shoulder_swing", "--output", str(arm)], user).returncode == 0
    r = run_cli(["compare", "--blend", str(arm), "--object", "Rig", "--bone", "UpperArm", "--save", str(cmp)], user)
    assert r.returncode == 0, r.stderr
    bpy.ops.wm.open_mainfile(filepath=str(cmp))
    rig = bpy.data.objects["Rig"]
    frames = key_frames_of(rig, "UpperArm")
    t = np.arange(frames[0], frames[-1] + 1e-9, 1 / 4)
    keys = quats_of(pose_matrices(rig, ["UpperArm"], frames)["UpperArm"][0])
    user_world = pose_matrices(rig, ["UpperArm"], frames)["UpperArm"][2]
    for label in ("Euler", "Quaternion", "SLERP", "SQUAD"):             # every twin: the key poses at the keys
        twin = pose_matrices(bpy.data.objects[f"Rig:UpperArm {label}"], ["UpperArm"], frames)["UpperArm"]
        assert angle_deg(quats_of(twin[0]), keys).max() < 0.01 and np.abs(twin[2] - user_world).max() < 1e-4, label
    for method in ("SLERP", "SQUAD"):                                    # ... and its method between them
        twin = quats_of(pose_matrices(bpy.data.objects[f"Rig:UpperArm {method}"], ["UpperArm"], t)["UpperArm"][0])
        assert angle_deg(twin, oracle(keys, frames, t, method)).max() < 0.01, method
    clip = tmp_path / "out" / "arm.mp4"
    r = run_cli(["render", "--blend", str(cmp), "--object", "Rig", "--bone", "UpperArm", "--output", str(clip),
                 "--frames", "8..9", "--panel-size", "160x90", "--panels", "quaternion,squad", "--keep-panels"], user)
    assert r.returncode == 0, r.stderr
    assert clip.stat().st_size > 0
    panels = tmp_path / "out" / "arm_panels"
    quat, squad = pixels(panels / "quaternion" / "f_0009.png"), pixels(panels / "squad" / "f_0009.png")
    assert np.abs(quat - squad).max() > 0.2                  # the arms differ between the twins at frame 9
    skin = np.array([0.85, 0.55, 0.4])                        # the flesh boxes' colour, under studio light
    seen = [np.linalg.norm(img - skin, axis=-1) < 0.35 for img in (quat, squad)]
    assert all(m.sum() > 20 for m in seen)                   # a rig is seen in each panel
    # the user's own rig moves as the Quaternion twin (Blender's curves): it must not show in the SQUAD panel
    assert (seen[0] & ~seen[1]).sum() > 10
    report = tmp_path / "report"
    r = run_cli(["report", "--blend", str(cmp), "--object", "Rig", "--bone", "UpperArm", "--clip", str(clip),
                 "--frames", "8..9", "--output", str(report)], user)
    assert r.returncode == 0, r.stderr
    html = (report / "index.html").read_text()
    assert '"clip": {"first": 8, "frames": 2' in html
    assert "Rig:UpperArm" in json.dumps(json.loads((report / "metrics.json").read_text()))
    assert "arm.mp4" in html and "QUATERNION" in html.upper()


def test_camera_on_a_bone_clip_sees_from_each_twin_camera(tmp_path):
    user = tmp_path / "user"
    crane, cmp = tmp_path / "crane.blend", tmp_path / "cmp.blend"
    assert run_cli(["samples", "build", "camera_crane", "--output", str(crane)], user).returncode == 0
    r = run_cli(["compare", "--blend", str(crane), "--save", str(cmp)], user)
    assert r.returncode == 0, r.stderr
    bpy.ops.wm.open_mainfile(filepath=str(cmp))                # each twin's camera: SLERP / SQUAD of the world keys
    frames = key_frames_of(bpy.data.objects["Rig"], "Arm")
    t = np.arange(frames[0], frames[-1] + 1e-9, 1 / 4)
    keys = world_quats(bpy.data.objects["Camera"], frames)
    for method in ("SLERP", "SQUAD"):
        seen = world_quats(bpy.data.objects[f"Camera Rig:Arm {method}"], t)
        assert angle_deg(seen, oracle(keys, frames, t, method)).max() < 0.01, method
        assert angle_deg(seen, oracle(keys, frames, t, "SQUAD" if method == "SLERP" else "SLERP")).max() > 0.5
    clip = tmp_path / "crane.mp4"
    r = run_cli(["render", "--blend", str(cmp), "--output", str(clip), "--frames", "12..12", "--panel-size",
                 "160x90", "--panels", "euler,squad", "--keep-panels"], user)
    assert r.returncode == 0, r.stderr
    euler = pixels(tmp_path / "crane_panels" / "euler" / "f_0012.png")
    squad = pixels(tmp_path / "crane_panels" / "squad" / "f_0012.png")
    assert np.abs(euler - squad).max() > 0.2                 # two cameras, two views
