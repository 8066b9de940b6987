"""The comparison clip and the report of a pose bone, from the CLI: each twin rig seen from the
scene camera, the user's own rig hidden in every panel; a camera on a bone seen from each twin's
camera copy. Oracle: the rendered panel images (pixels) and the files written."""

import json

import bpy
import numpy as np

from conftest import run_cli


def pixels(path):
    im = bpy.data.images.load(str(path))
    try:
        return np.array(im.pixels[:]).reshape(im.size[1], im.size[0], 4)[..., :3]
    finally:
        bpy.data.images.remove(im)


def test_bone_clip_and_report(tmp_path):
    user = tmp_path / "user"
    arm, cmp = tmp_path / "arm.blend", tmp_path / "cmp.blend"
    assert run_cli(["samples", "build", "shoulder_swing", "--output", str(arm)], user).returncode == 0
    r = run_cli(["compare", "--blend", str(arm), "--object", "Rig", "--bone", "UpperArm", "--save", str(cmp)], user)
    assert r.returncode == 0, r.stderr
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
    r = run_cli(["render", "--blend", str(cmp), "--object", "Rig", "--bone", "UpperArm", "--output",
                 str(tmp_path / "farm.mp4"), "--prepare", str(tmp_path / "farm.blend")], user)
    assert r.returncode == 1 and "a farm clip of a bone ('Rig:UpperArm') is not supported yet" in r.stderr
    report = tmp_path / "report"
    r = run_cli(["report", "--blend", str(cmp), "--object", "Rig", "--bone", "UpperArm", "--clip", str(clip),
                 "--output", str(report)], user)
    assert r.returncode == 0, r.stderr
    html = (report / "index.html").read_text()
    assert "Rig:UpperArm" in json.dumps(json.loads((report / "metrics.json").read_text()))
    assert "arm.mp4" in html and "QUATERNION" in html.upper()


def test_camera_on_a_bone_clip_sees_from_each_twin_camera(tmp_path):
    user = tmp_path / "user"
    crane, cmp = tmp_path / "crane.blend", tmp_path / "cmp.blend"
    assert run_cli(["samples", "build", "camera_crane", "--output", str(crane)], user).returncode == 0
    r = run_cli(["compare", "--blend", str(crane), "--save", str(cmp)], user)
    assert r.returncode == 0, r.stderr
    clip = tmp_path / "crane.mp4"
    r = run_cli(["render", "--blend", str(cmp), "--output", str(clip), "--frames", "12..12", "--panel-size",
                 "160x90", "--panels", "euler,squad", "--keep-panels"], user)
    assert r.returncode == 0, r.stderr
    euler = pixels(tmp_path / "crane_panels" / "euler" / "f_0012.png")
    squad = pixels(tmp_path / "crane_panels" / "squad" / "f_0012.png")
    assert np.abs(euler - squad).max() > 0.2                 # two cameras, two views
