"""The HTML report: its numbers against the test's own depsgraph measurements, the key
poses as keyed, and, in headless Chromium, the speed plot synchronized with the clip."""

import html
import json
import os
import re

import bpy
import numpy as np
import pytest

from addon.blender.animation import actions
from addon.blender.compare import twins as twin_lib
from addon.blender.output import report_inputs
from addon.samples.scenes import build_sample
from addon.blender.animation.target import Target
from browser import Browser, chromium
from flight_scene import run

FIRST, LAST, FPS = 34, 40, 24


def world_mats(objs, times):
    """Rotation matrices (scale removed) of each object's matrix_world at ``times``."""
    sc = bpy.context.scene
    out = {k: [] for k in objs}
    for t in times:
        sc.frame_set(int(np.floor(t)), subframe=float(t - np.floor(t)))
        for k, o in objs.items():
            m = np.array(o.matrix_world)[:3, :3]
            out[k].append(m / np.linalg.norm(m, axis=0))
    return {k: np.array(v) for k, v in out.items()}


def angles_deg(a, b):
    """Rotation angle between matching matrices of two stacks (own numpy)."""
    tr = np.einsum("nij,nij->n", a, b)            # trace(a bᵀ)
    return np.degrees(np.arccos(np.clip((tr - 1) / 2, -1, 1)))


@pytest.fixture
def report(registered, tmp_path):
    from addon.cli.commands import write_report
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    assert run("compare", cam) == {"FINISHED"}
    clip = tmp_path / "clip.mp4"
    assert run("render_comparison", cam, filepath=str(clip), panel_width=64, panel_height=36, frame_start=FIRST,
               frame_end=LAST, fps=FPS, panels={"EULER", "SQUAD"}) == {"FINISHED"}
    page = write_report(cam, str(tmp_path / "report"), str(clip), clip_frames=(FIRST, LAST))
    return cam, page, open(page, encoding="utf-8").read()


def table(page, table_id):
    body = re.search(rf"<table id={table_id}>(.*?)</table>", page, re.S).group(1)
    rows = re.findall(r"<tr[^>]*>(.*?)</tr>", body, re.S)
    cells = [[html.unescape(c) for c in re.findall(r"<t[hd]>(.*?)</t[hd]>", r, re.S)] for r in rows]
    return cells[0], cells[1:]


def test_figures_and_key_poses_match_own_measurements(report):
    cam, path, page = report
    twins = twin_lib.twins_of(cam.name)
    keys = sorted(p.frame for p in cam.qflight.keys)
    t = np.arange(keys[0], keys[-1] + 1e-9, 0.25)                 # own grid: quarter frames
    mats = world_mats(twins, t)
    head, rows = table(page, "figures")
    col = {h: i for i, h in enumerate(head)}
    labels = {"EULER": "Euler XYZ (Blender)", "QUATERNION": "Quaternion W/X/Y/Z (Blender)",
              "SLERP": "SLERP (Quaternion Flight)", "SQUAD": "SQUAD (Quaternion Flight)"}
    by_name = {r[0]: r for r in rows}
    at_keys = {k: v[np.searchsorted(t, keys)] for k, v in mats.items()}
    for kind, m in mats.items():
        speed = angles_deg(m[1:], m[:-1]) / 0.25
        row = by_name[labels[kind]]
        assert float(row[col["Mean speed (°/frame)"]]) == pytest.approx(speed.mean(), abs=0.01, rel=0.01), kind
        assert float(row[col["Peak speed (°/frame)"]]) == pytest.approx(speed.max(), abs=0.01, rel=0.01), kind
        geodesic = angles_deg(at_keys[kind][1:], at_keys[kind][:-1]).sum()
        assert float(row[col["Travel / geodesic"]]) == pytest.approx(speed.sum() * 0.25 / geodesic, abs=0.005), kind
        off = angles_deg(m, mats["SQUAD"]).max()
        assert float(row[col["Max off SQUAD (°)"]]) == pytest.approx(off, abs=0.05, rel=0.01), kind
    # every other column shows the exported figure it is named after
    doc = json.load(open(os.path.join(os.path.dirname(path), "metrics.json")))
    for kind, name in labels.items():
        m, row = doc["twins"][kind], by_name[name]
        assert float(row[col["at frame"]]) == pytest.approx(m["peak_speed_frame"])
        assert float(row[col["RMS accel. (°/frame²)"]]) == pytest.approx(m["rms_acceleration_deg_per_frame2"], abs=6e-4)
        assert float(row[col["Max jump at keys (°/frame)"]]) == pytest.approx(
            m["max_key_velocity_jump_deg_per_frame"], abs=6e-3)
        assert row[col["Gimbal frames"]] == (str(m["gimbal_frame_count"]) if kind == "EULER" else "–")
    # key poses, as keyed: the camera's own Euler curves at each key frame (Blender's evaluation)
    head, rows = table(page, "keyposes")
    assert head[-3:] == ["X (°)", "Y (°)", "Z (°)"] and "Euler XYZ" in page
    curves = {fc.array_index: fc for fc in cam.animation_data.action.fcurves if fc.data_path == "rotation_euler"} \
        if hasattr(cam.animation_data.action, "fcurves") and bpy.app.version < (5, 0, 0) else None
    if curves is None:
        curves = {fc.array_index: fc for fc in actions.object_fcurves(cam) if fc.data_path == "rotation_euler"}
    assert len(rows) == len(keys)
    for row, f in zip(rows, keys):
        assert float(row[1]) == f
        own = [np.degrees(curves[i].evaluate(f)) for i in range(3)]
        assert [float(v) for v in row[-3:]] == pytest.approx(own, abs=0.006)
    claims = re.search(r"<ul id=claims>(.*?)</ul>", page, re.S).group(1)
    assert claims.count("<li>") >= 3 and "gimbal" in claims.lower()


def own_frame_speed(twin, f):
    m = world_mats({"t": twin}, [f - 0.5, f + 0.5])["t"]
    return float(angles_deg(m[1:], m[:1])[0])


def test_plot_follows_the_video_and_seeks_it(report, tmp_path):
    cam, path, page = report
    assert chromium(), "chromium is installed by tools/install_sysdeps.sh"
    b = Browser()
    try:
        b.open("file://" + path)
        duration = b.eval("new Promise(r => { const v = document.getElementById('clip'); if (v.readyState >= 1) "
                          "r(v.duration); else v.addEventListener('loadedmetadata', () => r(v.duration)); })")
        assert duration == pytest.approx((LAST - FIRST + 1) / FPS, abs=0.01)
        # the plot's own scale: the key lines of key 2 (frame 25) and key 3 (frame 49)
        keyx = b.eval("Object.fromEntries([...document.querySelectorAll('line.key')].map("
                      "l => [l.dataset.frame, +l.getAttribute('x1')]))")
        x_of = lambda f: keyx["25"] + (f - 25) / 24 * (keyx["49"] - keyx["25"])       # noqa: E731

        def seek_to(seconds):
            return b.eval("new Promise(r => { const v = document.getElementById('clip'); "
                          "v.addEventListener('seeked', () => setTimeout(() => r([+document.getElementById('cursor')"
                          ".getAttribute('x1'), document.getElementById('readout').textContent]), 50), {once: true}); "
                          f"v.currentTime = {seconds}; }})")
        twins = twin_lib.twins_of(cam.name)
        for frame in (37, 40, 34):
            x, readout = seek_to((frame - FIRST + 0.5) / FPS)        # the middle of the frame's time
            assert x == pytest.approx(x_of(frame), abs=0.6), frame   # the cursor is on that frame
            assert readout.startswith(f"Frame {frame} ")
            for kind, name in (("EULER", "Euler XYZ (Blender)"), ("SQUAD", "SQUAD (Quaternion Flight)")):
                shown = float(re.search(re.escape(name) + r": (\d+\.\d\d)°/frame", readout).group(1))
                assert shown == pytest.approx(own_frame_speed(twins[kind], frame), abs=0.006)
        # a click on the plot at frame 36 moves the video there
        rect = b.eval("(() => { const s = document.getElementById('speedplot'), r = s.getBoundingClientRect(); "
                      "return [r.left, r.top, r.width, r.height, s.viewBox.baseVal.width, s.viewBox.baseVal.height]; })()")
        left, top, width, height, vw, vh = rect
        b.eval("new Promise(r => { window.__seeked = new Promise(s => document.getElementById('clip')"
               ".addEventListener('seeked', s, {once: true})); r(1); })")
        b.click(left + x_of(36) * width / vw, top + 0.5 * height)
        t = b.eval("window.__seeked.then(() => document.getElementById('clip').currentTime)")
        assert FIRST + int(np.floor(t * FPS)) == 36
        shot = b.screenshot(str(tmp_path / "report.png"))
    finally:
        b.close()
    img = bpy.data.images.load(shot)
    px = np.empty(img.size[0] * img.size[1] * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    px = px.reshape(img.size[1], img.size[0], 4)[::-1, :, :3]
    assert px.std() > 0.05                                            # not a blank page
    video = px[int(top) - 300:int(top) - 60, 20:300]                  # the clip above the plot has pictures
    assert video.std() > 0.05


@pytest.mark.parametrize("mode", ["QUATERNION", "AXIS_ANGLE", "ZXY"])
@pytest.mark.parametrize("baked", [False, True])
def test_key_poses_in_the_users_own_mode_and_units(registered, tmp_path, mode, baked):
    from addon.render.report_html import write_report
    from flight_scene import keyed_camera
    cam = keyed_camera(mode=mode)
    path = actions.rotation_path(mode)[0]
    curves = {fc.array_index: fc for fc in actions.object_fcurves(cam) if fc.data_path == path}
    keys = sorted({kp.co[0] for fc in curves.values() for kp in fc.keyframe_points})
    keyed = [[curves[i].evaluate(f) for i in range(len(curves))] for f in keys]     # Blender's own values
    assert run("capture_keys", cam) == {"FINISHED"}
    if baked:
        assert run("bake", cam) == {"FINISHED"} and cam.rotation_mode == "QUATERNION"
    assert run("compare", cam) == {"FINISHED"}
    page = open(write_report(str(tmp_path / "r"), json.loads(cam.qflight.comparison),
                             key_poses=report_inputs.key_pose_rows(Target(cam)))).read()
    head, rows = table(page, "keyposes")
    want = {"QUATERNION": ["W", "X", "Y", "Z"], "AXIS_ANGLE": ["Angle (°)", "Axis X", "Axis Y", "Axis Z"],
            "ZXY": ["X (°)", "Y (°)", "Z (°)"]}[mode]
    assert head[-len(want):] == want and len(rows) == len(keys)
    for row, f, v in zip(rows, keys, keyed):
        own = np.degrees(v) if mode == "ZXY" else [np.degrees(v[0])] + v[1:] if mode == "AXIS_ANGLE" else v
        shown = [float(x) for x in row[-len(want):]]
        tol = {"ZXY": [0.006] * 3, "AXIS_ANGLE": [0.006] + [6e-5] * 3, "QUATERNION": [6e-5] * 4}[mode]
        assert float(row[1]) == f
        for a, b, t in zip(shown, own, tol):                      # as printed: 2 decimals for degrees, 4 else
            assert a == pytest.approx(b, abs=t), (f, shown, own)
