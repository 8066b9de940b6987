"""The Smoothed twin (Compare with Smooth above 0): its panel in the clip, and Export measuring it again.

Oracles: the depsgraph's world matrices read by the test (frame_set, matrix_world), the test's
own numpy (angles, RMS angular acceleration, test_smooth's helpers), stills the test renders
itself from a camera it places where the depsgraph puts each twin, and the clip decoded by
Blender's own movie reader.
"""

import json
import os

import bpy
import numpy as np
import pytest
from mathutils import Quaternion

from addon.blender.animation import actions
from addon.blender.compare.twins import panel_twins
from addon.blender.output import clip, farm
from addon.blender.output.vse import set_png
from addon.samples.scenes import build_sample
from addon.ui import panel_state
from clip_frames import clip_frame, pixels
from flight_scene import run
from test_smooth import _angle_deg, _rms_acc, _world

PW, PH = 320, 180                     # big enough to see a departure under 1° (28 mm lens: ~5 px a degree)


@pytest.fixture
def compared(registered):
    scene, cam = build_sample("recorded_camera", bpy.context.scene)
    assert cam.qflight.smooth_deg == 1.0
    assert run("compare", cam) == {"FINISHED"}
    doc = json.loads(cam.qflight.comparison)
    return scene, cam, doc


def _twin(doc, key):
    return bpy.data.objects[doc["smoothing"][key]]


def _still(scene, twin, frame, path):
    """What a camera placed where the depsgraph puts ``twin`` at ``frame`` sees, rendered by the test:
    RGB (PH, PW, 3), row 0 at the top."""
    scene.frame_set(frame)
    eye = bpy.data.objects.new("Oracle eye", twin.data)
    scene.collection.objects.link(eye)
    eye.matrix_world = twin.matrix_world.copy()
    r = scene.render
    scene.camera, r.engine = eye, "BLENDER_WORKBENCH"
    r.resolution_x, r.resolution_y, r.resolution_percentage = PW, PH, 100
    scene.view_settings.view_transform = "Standard"
    set_png(scene, str(path))
    bpy.ops.render.render(write_still=True)
    bpy.data.objects.remove(eye)
    return pixels(path)[::-1]


def _cut(frame, rect):
    x0, y0, x1, y1 = rect
    return frame[y0:y1, x0:x1]


def test_the_clip_has_a_fifth_panel_that_shows_the_smoothed_twin(compared, tmp_path):
    scene, cam, doc = compared
    rec, smo = _twin(doc, "recording_twin"), _twin(doc, "smoothed_twin")
    frames = np.arange(2.0, 240.0)
    worst = int(frames[np.argmax(_angle_deg(_world(rec, frames)[0], _world(smo, frames)[0]))])
    out = tmp_path / "five.mp4"
    assert run("render_comparison", cam, filepath=str(out), panel_width=PW, panel_height=PH,
               frame_start=worst - 1, frame_end=worst + 1, fps=24) == {"FINISHED"}
    mc = bpy.data.movieclips.load(str(out))
    w, h = tuple(mc.size)
    assert mc.frame_duration == 3 and w % 2 == 0 and h % 2 == 0
    assert 3 * PW < w < 3 * PW + 40 and 2 * PH < h < 3 * PH        # three columns, two rows: readable
    lay = clip.Layout(5, PW, PH)
    assert (w, h) == (lay.width, lay.height)
    f = clip_frame(str(out), 2)                                     # the frame ``worst``
    shown = [_cut(f, lay.picture(i)) for i in range(5)]
    for i in range(5):
        assert shown[i].std() > 0.05 and _cut(f, lay.label_line(i)).std() > 0.1    # a picture, a caption
    empty = _cut(f, (lay.picture(2)[0], lay.picture(4)[1], lay.width - 4, lay.height - 4))
    assert empty.std() < 0.01                                       # the sixth slot is left plain
    # every recorded frame is a key pose of the four: they show the recording alike
    for i in (0, 1, 3):
        assert np.abs(shown[i] - shown[2]).mean() < 0.01
    # the fifth differs from them as the Smoothed twin's view differs from the recording's
    want = _still(scene, smo, worst, tmp_path / "smo.png") - _still(scene, rec, worst, tmp_path / "rec.png")
    got, noise = shown[4] - shown[2], shown[0] - shown[2]
    assert (np.abs(want) > 0.05).mean() > 0.005                     # edges moved: the views differ
    assert np.corrcoef(got.ravel(), want.ravel())[0, 1] > 0.8        # where they differ, and how
    assert 0.7 < np.sum(got * want) / np.sum(want * want) < 1.3      # by as much
    assert abs(np.corrcoef(noise.ravel(), want.ravel())[0, 1]) < 0.2  # (a recording panel: H.264 noise only)


def test_without_smooth_the_clip_and_the_farm_file_have_four_panels(compared, tmp_path):
    scene, cam, doc = compared
    smo_name = doc["smoothing"]["smoothed_twin"]
    cam.qflight.smooth_deg = 0.0
    assert run("compare", cam) == {"FINISHED"}                      # Compare again, Smooth off
    assert smo_name not in bpy.data.objects and "smoothing" not in json.loads(cam.qflight.comparison)
    out = tmp_path / "four.mp4"
    assert run("render_comparison", cam, filepath=str(out), panel_width=64, panel_height=36,
               frame_start=10, frame_end=11, fps=24) == {"FINISHED"}
    w, h = tuple(bpy.data.movieclips.load(str(out)).size)
    lay = clip.Layout(4, 64, 36)
    assert 2 * 64 < w < 3 * 64 and h > 2 * 36 and (w, h) == (lay.width, lay.height)     # two columns, 2×2
    req = clip.clip_request(str(tmp_path / "farm.mp4"), 10, 11, "BLENDER_WORKBENCH", 64, 36, 24, "t", None,
                            False, scene)
    farm.prepare_farm_panels(scene, panel_twins(cam.name), req)
    assert sorted(farm.prepared_panels()) == ["EULER", "QUATERNION", "SLERP", "SQUAD"]
    assert farm.prepared_job_values(str(tmp_path / "farm.mp4"))[1] == ["Euler", "Quaternion", "Slerp", "Squad"]


def test_export_measures_the_smoothed_twin_again(compared, tmp_path):
    scene, cam, doc = compared
    rec, smo = _twin(doc, "recording_twin"), _twin(doc, "smoothed_twin")
    # the user edits the Smoothed twin after Compare: a new key at frame 100, turned 4° off its curve
    scene.frame_set(100)
    q = smo.rotation_quaternion.copy()
    smo.rotation_quaternion = Quaternion((0.3, 0.8, 0.5), np.radians(4.0)) @ q
    assert smo.keyframe_insert("rotation_quaternion", frame=100)
    path = tmp_path / "m.json"
    assert run("export_metrics", cam, filepath=str(path), plots=False) == {"FINISHED"}
    got = json.loads(path.read_text())
    fig, old = got["smoothing"], doc["smoothing"]
    f = np.asarray(doc["key_frames"])
    t = np.arange(f[0] * 4, f[-1] * 4 + 1) / 4                      # the comparison's 4 samples a frame
    rec_q, smo_q = _world(rec, t)[0], _world(smo, t)[0]
    dev = _angle_deg(rec_q, smo_q)
    at = np.searchsorted(t, f)
    assert dev.max() > 2.0 > old["max_departure_deg"]               # the edit shows in the twin
    assert fig["max_departure_deg"] == pytest.approx(dev.max(), abs=1e-3)
    assert fig["max_departure_frame"] == pytest.approx(t[np.argmax(dev)], abs=0.25)
    assert fig["jitter_after_deg_per_frame2"] == pytest.approx(_rms_acc(smo_q[at], f), rel=1e-2)
    assert fig["jitter_after_deg_per_frame2"] > 1.5 * old["jitter_after_deg_per_frame2"]
    assert fig["jitter_before_deg_per_frame2"] == pytest.approx(old["jitter_before_deg_per_frame2"], rel=1e-9)
    keys = [fc for fc in actions.object_fcurves(smo) if fc.data_path == "rotation_quaternion"]
    assert fig["rotation_keys"] == len(keys[0].keyframe_points) == old["rotation_keys"] + 1
    # the twins nobody edited measure as they did at Compare
    assert got["twins"] == doc["twins"]
    # the Flight tab shows what the file says
    shown = [v for v in panel_state.comparison_view(cam).verdicts if v.startswith("Smoothed (1°)")]
    assert len(shown) == 1 and f"largest departure {fig['max_departure_deg']:.3f}°" in shown[0]
    assert os.path.isfile(tmp_path / "m.csv")
    # the Smoothed twin deleted: no figures of it are written (none stale), the rest as before
    bpy.data.objects.remove(smo)
    assert run("export_metrics", cam, filepath=str(path), plots=False) == {"FINISHED"}
    again = json.loads(path.read_text())
    assert "smoothing" not in again and again["twins"] == doc["twins"]
