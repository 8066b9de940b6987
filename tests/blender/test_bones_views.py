"""The view pictures of a camera carried by a bone (issue 15): Export Metrics' horizon tilt (roll) and
view direction (trace) of each twin are those of the twin's own copy of the camera, not the bone's axes.

Oracle: the twin camera's world matrix as the depsgraph evaluates it (mathutils) at the very times the
plots are drawn at; the tilt and the view direction computed here, in numpy. The camera is mounted on
the bone turned 90° about X, so the bone's axes and the camera's differ."""

import json
import math

import bpy
import numpy as np

from addon.blender.animation import twin_marks
from addon.blender.output import metrics_files
from bone_rig import key_bone, pose_matrices, rig, set_frame
from flight_scene import run

KINDS = ("Euler", "Quaternion", "SLERP", "SQUAD")


def mounted_camera(obj, bone):
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.parent, cam.parent_type, cam.parent_bone = obj, "BONE", bone
    cam.rotation_euler = (math.pi / 2, 0.0, 0.0)             # turned 90° about X on the bone
    bpy.context.scene.camera = cam
    return cam


def between_deg(a, b):
    """Angles (degrees) between the directions a[i] and b[i] (atan2 of |a×b| and a·b: exact near 0)."""
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b)))


def world_rotations(obj, times):
    """(n, 3, 3) rotation parts of ``obj``'s evaluated world matrix at ``times`` (scale divided out)."""
    out = []
    for t in times:
        set_frame(t)
        m = np.array(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).matrix_world)[:3, :3]
        out.append(m / np.linalg.norm(m, axis=0))
    return np.array(out)


def plotted(monkeypatch, obj, path, **kw):
    """What Export Metrics hands the roll and trace pictures: (times, tilts, times, directions)."""
    seen = {}
    roll, trace = metrics_files.roll_chart, metrics_files.trace_chart

    def spy_roll(times, tilts, *a, **k):
        seen["roll"] = (np.array(times), {k_: np.array(v) for k_, v in tilts.items()})
        return roll(times, tilts, *a, **k)

    def spy_trace(directions, labels, times=None, *a, **k):
        seen["trace"] = (np.array(times), {k_: np.array(v) for k_, v in directions.items()})
        return trace(directions, labels, times, *a, **k)
    monkeypatch.setattr(metrics_files, "roll_chart", spy_roll)
    monkeypatch.setattr(metrics_files, "trace_chart", spy_trace)
    assert run("export_metrics", obj, filepath=path, **kw) == {"FINISHED"}
    return seen["roll"] + seen["trace"]


def test_roll_and_trace_of_a_camera_on_a_bone_are_the_twin_cameras(registered, monkeypatch, tmp_path):
    obj = rig()
    key_bone(obj, "Lower")
    mounted_camera(obj, "Lower")
    names = [{"name": "Lower"}]
    assert run("capture_keys", obj, bones=names) == {"FINISHED"}
    assert run("compare", obj, bones=names) == {"FINISHED"}
    t_roll, tilts, t_trace, directions = plotted(monkeypatch, obj, str(tmp_path / "m.json"), bones=names)
    assert np.array_equal(t_roll, t_trace) and len(t_roll) > 100
    coll = bpy.data.collections["Flight Comparison"]
    views, rotations = {}, {}
    for kind in KINDS:
        twin = coll.objects[f"Rig:Lower {kind}"]
        cams = [o for o in coll.objects if o.parent == twin and o.type == "CAMERA"]
        assert len(cams) == 1, kind
        r = world_rotations(cams[0], t_roll)                     # columns: the camera's right, up, back
        look = -r[:, :, 2]
        key = kind.upper()
        views[key], rotations[key] = look, r
        got = directions[key]
        assert between_deg(got, look).max() < 1e-3, kind
        want = np.degrees(np.arctan2(r[:, 2, 0], r[:, 2, 1]))    # the right axis out of the horizontal plane
        margin = np.abs(look[:, 2]) - np.cos(np.radians(5.0))     # no horizon within 5° of straight up or down
        have = np.isfinite(tilts[key])
        assert not (have & (margin > 1e-6)).any() and not (~have & (margin < -1e-6)).any(), kind
        assert have.mean() > 0.5, kind
        off = (tilts[key][have] - want[have] + 180.0) % 360.0 - 180.0
        assert np.abs(off).max() < 0.01, kind
        # the bone's own axes look elsewhere: what the pictures showed before
        bone = pose_matrices(twin, ["Lower"], t_roll[::8])["Lower"][2][:, :3, :3]
        bone_look = -(bone / np.linalg.norm(bone, axis=1, keepdims=True))[:, :, 2]
        assert between_deg(bone_look, look[::8]).min() > 45, kind
    # and the twins are told apart by what their cameras see
    assert between_deg(views["QUATERNION"], views["SQUAD"]).max() > 1
    # the speeds are measured on the bone; a fixed mount leaves them as the camera's
    doc = json.loads((tmp_path / "m.json").read_text())
    for key, r in rotations.items():
        turn = np.einsum("nij,nkj->nik", r[1:], r[:-1])          # R(t + dt) R(t)ᵀ
        step = np.degrees(np.arccos(np.clip((np.trace(turn, axis1=1, axis2=2) - 1) / 2, -1, 1)))
        peak = (step / np.diff(t_roll)).max()
        assert abs(doc["twins"][key]["peak_speed_deg_per_frame"] - peak) < 1e-3 * peak, key


def test_a_rig_with_two_cameras_is_seen_through_the_one_compared(registered, monkeypatch, tmp_path):
    # Two cameras ride the bone, looking different ways; the scene shoots through the first. Compared
    # through the second, every twin's panel and view pictures are its copy of the second.
    obj = rig()
    key_bone(obj, "Lower")
    first = mounted_camera(obj, "Lower")
    second = mounted_camera(obj, "Lower")
    second.rotation_euler = (0.0, -math.pi / 2, 0.0)           # turned -90° about Y on the bone
    bpy.context.scene.camera = first
    assert run("capture_keys", second) == {"FINISHED"}
    assert run("compare", second) == {"FINISHED"}
    t_roll, _, _, directions = plotted(monkeypatch, second, str(tmp_path / "m.json"))
    coll = bpy.data.collections["Flight Comparison"]
    for kind in KINDS:
        twin = coll.objects[f"Rig:Lower {kind}"]
        copies = {o.data.name: o for o in coll.objects if o.parent == twin and o.type == "CAMERA"}
        assert len(copies) == 2, kind
        mine = copies[second.data.name]
        look = -world_rotations(mine, t_roll)[:, :, 2]
        other = -world_rotations(copies[first.data.name], t_roll)[:, :, 2]
        assert between_deg(directions[kind.upper()], look).max() < 1e-3, kind
        assert between_deg(other, look).min() > 45, kind          # the first camera looks elsewhere
        assert twin_marks.panel_camera(twin, bpy.context.scene) == mine, kind
