"""qflight.compare: twins, metrics from Blender's evaluation, plots, export, rebuild, undo."""

import csv
import json

import bpy
import numpy as np
import pytest
from mathutils import Quaternion

from addon import core
from addon.blender.animation import actions
from addon.blender.animation import keyframes
from addon.blender.animation import curves as anim_curves
from addon.blender.compare import twins as twin_lib
from addon.blender.animation import twin_marks
from addon.blender.compare.gimbal import near_gimbal_lock
from addon.render.plots import COLORS
from addon.blender.animation.target import Target
from flight_scene import curve_snapshot, keyed_camera, run


def compared(obj, **kw):
    run("capture_keys", obj)
    assert run("compare", obj, **kw) == {"FINISHED"}
    return json.loads(obj.qflight.comparison), twin_lib.twins_of(obj.name)


def test_four_twins_share_one_location_path(registered):
    cam = keyed_camera(mode="QUATERNION")
    doc, twins = compared(cam)
    assert list(twins) == ["EULER", "QUATERNION", "SLERP", "SQUAD"]
    assert all(t.users_collection[0].name == twin_marks.COLLECTION for t in twins.values())
    paths = [curve_snapshot([fc for fc in actions.object_fcurves(t) if fc.data_path == "location"])
             for t in twins.values()]
    assert all(p == paths[0] for p in paths)
    assert twins["EULER"].rotation_mode == "XYZ" and twins["SQUAD"].rotation_mode == "QUATERNION"
    assert set(doc["twins"]) == set(twins)


def test_euler_twin_is_what_blender_keying_writes(registered):
    # The user animated in quaternion mode; the twin keys the poses as an animator's
    # Euler keying would: each key converted compatibly with the one before by Blender.
    cam = keyed_camera(mode="QUATERNION")
    _, twins = compared(cam, euler_order="ZXY")
    ref = bpy.data.objects.new("Ref", None)
    bpy.context.scene.collection.objects.link(ref)
    ref.rotation_mode = "ZXY"
    prev = None
    for pose in sorted(cam.qflight.keys, key=lambda p: p.frame):
        q = Quaternion(tuple(pose.rotation))
        prev = q.to_euler("ZXY", prev) if prev else q.to_euler("ZXY")
        ref.rotation_euler = prev
        ref.keyframe_insert("rotation_euler", frame=pose.frame)
    twin_curves = [fc for fc in actions.object_fcurves(twins["EULER"]) if fc.data_path == "rotation_euler"]
    ours, theirs = curve_snapshot(twin_curves), curve_snapshot(actions.object_fcurves(ref))
    assert ours.keys() == theirs.keys()
    for key in ours:
        for a, b in zip(ours[key][:3], theirs[key][:3]):          # keys and both handles
            assert np.allclose(a, b, atol=2e-5)
        assert ours[key][3] == theirs[key][3] == ["BEZIER"] * len(cam.qflight.keys)
    t = np.linspace(1, 97, 200)
    assert np.allclose(anim_curves.evaluate_channel(Target(twins["EULER"]), "rotation_euler", 3, t),
                       anim_curves.evaluate_channel(Target(ref), "rotation_euler", 3, t), atol=2e-5)


def test_euler_twin_keeps_the_users_own_euler_curves(registered):
    cam = keyed_camera(mode="XYZ")
    fc = next(f for f in actions.object_fcurves(cam) if f.data_path == "rotation_euler")
    fc.keyframe_points[2].handle_left_type = "FREE"                  # a hand-edited handle
    fc.keyframe_points[2].handle_left = (45.0, 3.0)
    fc.update()
    own = curve_snapshot([f for f in actions.object_fcurves(cam) if f.data_path == "rotation_euler"])
    _, twins = compared(cam)
    assert curve_snapshot([f for f in actions.object_fcurves(twins["EULER"])
                           if f.data_path == "rotation_euler"]) == own
    assert cam.rotation_mode == "XYZ" and not cam.qflight.is_baked      # the user's object is unchanged


def test_gimbal_dive_euler_whips_round(registered):
    doc, _ = compared(keyed_camera())
    e, s = doc["twins"]["EULER"], doc["twins"]["SQUAD"]
    print(f"\n  gimbal dive: Euler peak {e['peak_speed_deg_per_frame']:.2f}°/frame against SQUAD "
          f"{s['peak_speed_deg_per_frame']:.2f}; {e['gimbal_frame_count']} gimbal frames")
    assert e["peak_speed_deg_per_frame"] >= 2 * s["peak_speed_deg_per_frame"]
    assert e["gimbal_frame_count"] >= 5 and 49.0 in e["gimbal_frames"]
    assert "near gimbal lock" in e["verdict"] and "near gimbal lock" not in s["verdict"]
    assert doc["seed_claims"]["gimbal_lock"]["peak_speed_ratio_euler_to_squad"] >= 2


def test_near_the_lock_but_off_it_euler_stays_smooth_and_says_so(registered):
    # Roll up to 80°: Blender's compatible Euler curves have nothing to flip.
    from addon.samples.flights import SampleFlight
    q = core.from_euler(np.radians([(90, 0, 0), (70, 40, 90), (50, 80, 180), (40, 60, 270)]), "XYZ")
    flight = SampleFlight("near", [1, 25, 49, 73], np.zeros((4, 3)), q, "XYZ", "")
    doc, _ = compared(keyed_camera(flight=flight))
    e, s = doc["twins"]["EULER"], doc["twins"]["SQUAD"]
    assert e["gimbal_frame_count"] == 0
    assert e["peak_speed_deg_per_frame"] < 1.5 * s["peak_speed_deg_per_frame"]
    assert e["max_deviation_from_squad_deg"] < 20


def test_opposite_hemispheres_native_quaternion_goes_the_long_way(registered):
    # Two quaternion keys 200° apart as stored (dot < 0): Blender's W/X/Y/Z curves take
    # the long way round; SLERP and SQUAD take the short 160°.
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "QUATERNION"
    q1 = core.from_axis_angle([0, 0, 1], np.radians(200))            # w = cos 100° < 0
    keyframes.key_property(cam, "rotation_quaternion", [1, 41], [[1, 0, 0, 0], q1])
    doc, _ = compared(cam)
    n, sl, sq = (doc["twins"][k]["travelled_deg"] for k in ("QUATERNION", "SLERP", "SQUAD"))
    assert sl == pytest.approx(160, abs=0.1) and sq == pytest.approx(160, abs=0.1)
    assert n == pytest.approx(200, abs=0.5)
    assert doc["twins"]["QUATERNION"]["min_quaternion_norm"] < 0.7      # |q| shrinks on the way
    q = doc["twins"]["QUATERNION"]
    assert q["travel_ratio"] == pytest.approx(200 / 160, abs=0.005)
    assert "turns 25% farther than needed" in q["verdict"]
    assert "farther" not in doc["twins"]["SLERP"]["verdict"]


def test_metrics_agree_with_rotation_matrices(registered):
    doc, twins = compared(keyed_camera(), subframes=1)
    sc = bpy.context.scene
    frames = np.arange(1, 98)
    for kind, twin in twins.items():
        mats = []
        for f in frames:
            sc.frame_set(int(f))
            mats.append(np.array(twin.matrix_world.to_3x3().normalized()))
        mats = np.array(mats)
        rel = np.einsum("nji,njk->nik", mats[:-1], mats[1:])            # R_k^T R_{k+1}
        speed = np.degrees(np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1)))
        m = doc["twins"][kind]
        assert m["peak_speed_deg_per_frame"] == pytest.approx(speed.max(), abs=2e-3), kind
        assert m["mean_speed_deg_per_frame"] == pytest.approx(speed.mean(), abs=2e-3), kind
        assert m["travelled_deg"] == pytest.approx(speed.sum(), abs=0.05), kind


def test_rerun_leaves_one_collection_and_undo_removes_it(registered):
    cam = keyed_camera()
    run("capture_keys", cam)
    bpy.ops.ed.undo_push(message="captured")
    run("compare", cam)
    run("compare", cam)
    assert [c.name for c in bpy.data.collections] == [twin_marks.COLLECTION]
    assert len(bpy.data.objects) == 5 and len(twin_lib.twins_of("Cam")) == 4
    bpy.ops.ed.undo_push(message="compared")
    bpy.ops.ed.undo()
    assert twin_marks.COLLECTION not in bpy.data.collections and len(bpy.data.objects) == 1
    assert not bpy.data.objects["Cam"].qflight.comparison


def test_compare_needs_two_key_poses(registered):
    cam = bpy.data.objects.new("Cam", None)
    bpy.context.scene.collection.objects.link(cam)
    with pytest.raises(RuntimeError, match="'Cam' has 0 key poses: Compare needs two or more"):
        run("compare", cam)
    assert twin_marks.COLLECTION not in bpy.data.collections


def test_export_json_csv_and_plots(registered, tmp_path):
    cam = keyed_camera()
    doc, twins = compared(cam)
    base = tmp_path / "out" / "flight"
    assert run("export_metrics", cam, filepath=str(base) + ".json") == {"FINISHED"}
    data = json.loads((tmp_path / "out" / "flight.json").read_text())
    assert data["twins"]["EULER"]["peak_speed_deg_per_frame"] == pytest.approx(
        doc["twins"]["EULER"]["peak_speed_deg_per_frame"])
    assert set(data["seed_claims"]) == {"composition", "linmat", "compactness", "gimbal_lock"}
    assert data["seed_claims"]["linmat"]["max_orthonormality_error"] > 0.1      # LinMat leaves SO(3)
    rows = list(csv.DictReader(open(tmp_path / "out" / "flight.csv")))
    assert [r["twin"] for r in rows] == list(twins) and "peak_speed_deg_per_frame" in rows[0]
    from addon.blender.output.metrics_files import PLOTS
    for plot in PLOTS:
        name = f"flight_{plot}.png"
        img = bpy.data.images.load(str(tmp_path / "out" / name))
        size = tuple(img.size)
        assert min(size) >= 400, (name, size)
        px = np.empty(size[0] * size[1] * 4, dtype=np.float32)
        img.pixels.foreach_get(px)
        px = px.reshape(-1, 4)[:, :3]
        assert px.std() > 0.05                                              # not blank
        for kind in twins:                                                  # every twin's colour
            assert (np.abs(px - np.array(COLORS[kind][:3])).max(axis=1) < 0.02).sum() > 50, (name, kind)


def test_export_needs_a_comparison(registered):
    cam = keyed_camera()
    with bpy.context.temp_override(active_object=cam, object=cam):
        assert not bpy.ops.qflight.export_metrics.poll()


def euler_camera(name, middle_deg, mode="XYZ"):
    """A camera keyed in Euler ``mode`` whose middle angle takes ``middle_deg`` at its keys."""
    cam = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = mode
    values = np.zeros((len(middle_deg), 3))
    values[:, "XYZ".index(mode[1])] = np.radians(middle_deg)
    values[:, "XYZ".index(mode[0])] = np.radians(np.linspace(10, 80, len(middle_deg)))
    keyframes.key_property(cam, "rotation_euler", np.arange(len(middle_deg)) * 10 + 1, values)
    return cam


def test_gimbal_warning_for_the_users_euler_animation(registered):
    assert "Euler XYZ: the Y angle reaches gimbal lock" in near_gimbal_lock(Target(keyed_camera("Dive")))
    # Euler cameras that reach the branch that reads the middle angle's keys
    assert near_gimbal_lock(Target(euler_camera("Clear", [0, 40, 84, 30]))) is None              # 6° off: clear
    assert near_gimbal_lock(Target(euler_camera("Clear2", [-84, -20, -84]))) is None
    assert near_gimbal_lock(Target(euler_camera("Clear3", [264, 250, 180]))) is None               # 270° is -90°
    assert "reaches gimbal lock" in near_gimbal_lock(Target(euler_camera("Near", [0, 40, 86, 30])))   # 4° off
    assert "reaches gimbal lock" in near_gimbal_lock(Target(euler_camera("Below", [0, -40, -93.5])))  # 3.5° off
    assert near_gimbal_lock(Target(euler_camera("Margin", [0, 40, 86, 30])), margin_deg=3.0) is None
    assert "the X angle" in near_gimbal_lock(Target(euler_camera("Across", [60, 120], mode="ZXY")))   # crosses 90°
    assert near_gimbal_lock(Target(euler_camera("Calm", [60, 80], mode="ZXY"))) is None
    assert near_gimbal_lock(Target(keyed_camera("Quat", mode="QUATERNION"))) is None             # not Euler at all


def test_optional_euler_filter_is_blenders_own(registered):
    # The user's Euler keys jump from 170° to -170° (a 340° swing the long way round);
    # Blender's Discontinuity (Euler) Filter on the twin makes it the short 20°.
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    other = bpy.data.objects.new("Other", None)
    bpy.context.scene.collection.objects.link(other)
    other.select_set(True)
    keyframes.key_property(cam, "rotation_euler", [1, 21, 41, 61],
                         np.radians([(90, 0, 0), (90, 0, 170), (90, 0, -170), (90, 0, -100)]))
    raw, _ = compared(cam)
    assert run("compare", cam, euler_filter=True) == {"FINISHED"}
    filtered = json.loads(cam.qflight.comparison)
    assert raw["twins"]["EULER"]["travelled_deg"] > filtered["twins"]["EULER"]["travelled_deg"] + 300
    zf = next(f for f in actions.object_fcurves(twin_lib.twins_of("Cam")["EULER"])
              if f.data_path == "rotation_euler" and f.array_index == 2)
    assert np.degrees(zf.keyframe_points[2].co[1]) == pytest.approx(190, abs=1e-3)
    assert other.select_get() and not cam.select_get()                 # selection put back
    assert [a.type for a in bpy.context.window.screen.areas][0] != "GRAPH_EDITOR"


def test_a_constraint_that_decides_the_rotation_hides_the_curves_shrink_from_the_verdict(registered):
    """With a Track To at full influence the W/X/Y/Z curves' |q| shrink has no effect on the camera:
    the Quaternion verdict does not report it (muted, it does)."""
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "QUATERNION"
    q1 = core.from_axis_angle([0, 0, 1], np.radians(200))
    keyframes.key_property(cam, "rotation_quaternion", [1, 41], [[1, 0, 0, 0], q1])
    aim = bpy.data.objects.new("Aim", None)
    bpy.context.scene.collection.objects.link(aim)
    aim.location = (0.0, 5.0, 0.0)
    con = cam.constraints.new("TRACK_TO")
    con.target = aim
    doc, _ = compared(cam)
    q = doc["twins"]["QUATERNION"]
    assert "min_quaternion_norm" not in q and "shrinks" not in q["verdict"]
    con.mute = True
    doc, _ = compared(cam)
    assert doc["twins"]["QUATERNION"]["min_quaternion_norm"] < 0.7
    assert "shrinks" in doc["twins"]["QUATERNION"]["verdict"]
