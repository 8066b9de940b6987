"""The recorded-camera sample, Compare of a smoothed flight with the recording, and the CLI.

Oracle: the depsgraph's world matrices and the test's own numpy; the sample's truth is
its known smooth path (addon.samples.flights.recorded_camera).
"""

import json

import bpy
import numpy as np
import pytest

from addon import core
from addon.blender.animation import actions
from addon.samples.flights import recorded_camera
from addon.samples.scenes import build_sample
from addon.ui import panel_state
from conftest import run_cli
from flight_scene import run
from test_smooth import _angle_deg, _rms_acc, _slerp_between_frames, _world


@pytest.fixture
def sample(registered):
    scene, cam = build_sample("recorded_camera", bpy.context.scene)
    return recorded_camera(), cam


def test_the_sample_is_a_jittery_recording_that_bakes_smooth(sample):
    truth, cam = sample
    f = truth.frames
    assert len(cam.qflight.keys) == len(f) == 240 and cam.qflight.smooth_deg == 1.0
    recorded, _ = _world(cam, f)
    assert _angle_deg(recorded, truth.quaternions).max() < 1e-3          # the key poses are the recording
    tc = np.arange(f[0] * 8, f[-1] * 8 + 1) / 8
    assert run("bake", cam, method="SLERP") == {"FINISHED"}               # the sample's own Smooth, 1°
    flight, _ = _world(cam, tc)
    assert _angle_deg(flight, _slerp_between_frames(f, recorded, tc)).max() <= 1.0
    at = np.searchsorted(tc, f)
    assert np.sqrt(np.mean(_angle_deg(flight[at], truth.truth_quaternions) ** 2)) < \
        0.5 * np.sqrt(np.mean(_angle_deg(recorded, truth.truth_quaternions) ** 2))
    assert _rms_acc(flight[at], f) < 0.25 * _rms_acc(recorded, f)
    assert cam.qflight.last_keys <= 24


def test_the_sample_passes_near_gimbal_lock(sample):
    truth, cam = sample
    roll = np.degrees(core.to_euler(truth.truth_quaternions, "XYZ")[:, 1])
    assert 80 < np.abs(roll).max() < 90                                    # Euler XYZ's middle angle near 90°


def test_compare_measures_the_smoothed_flight_against_the_recording(sample):
    truth, cam = sample
    assert run("compare", cam) == {"FINISHED"}
    doc = json.loads(cam.qflight.comparison)
    fig = doc["smoothing"]
    rec_twin, smooth_twin = bpy.data.objects[fig["recording_twin"]], bpy.data.objects[fig["smoothed_twin"]]
    f = truth.frames
    t = np.arange(f[0] * 4, f[-1] * 4 + 1) / 4                            # the comparison's 4 samples a frame
    rec_q, _ = _world(rec_twin, t)
    smo_q, _ = _world(smooth_twin, t)
    own, _ = _world(cam, f)
    at = np.searchsorted(t, f)
    assert _angle_deg(rec_q[at], own).max() < 1e-3                        # the recording twin is the recording
    dev = _angle_deg(rec_q, smo_q)
    assert fig["max_departure_deg"] == pytest.approx(dev.max(), abs=1e-3) and dev.max() <= 1.0
    assert fig["jitter_before_deg_per_frame2"] == pytest.approx(_rms_acc(rec_q[at], f), rel=1e-3)
    assert fig["jitter_after_deg_per_frame2"] == pytest.approx(_rms_acc(smo_q[at], f), rel=1e-2)
    assert fig["jitter_after_deg_per_frame2"] < 0.25 * fig["jitter_before_deg_per_frame2"]
    keys = [fc for fc in actions.object_fcurves(smooth_twin) if fc.data_path == "rotation_quaternion"]
    assert fig["rotation_keys"] == len(keys[0].keyframe_points) <= 24
    shown = [v for v in panel_state.comparison_view(cam).verdicts if "Smoothed (1°) against the recording" in v]
    assert len(shown) == 1 and f"{fig['rotation_keys']} rotation keys for 240 recorded poses" in shown[0]


def test_cli_smooth(tmp_path):
    blend = tmp_path / "rec.blend"
    r = run_cli(["samples", "list"], tmp_path / "user")
    assert r.returncode == 0 and "recorded_camera" in r.stdout
    r = run_cli(["samples", "build", "recorded_camera", "--output", str(blend)], tmp_path / "user")
    assert r.returncode == 0, r.stderr
    before = blend.read_bytes()
    r = run_cli(["bake", "--blend", str(blend), "--smooth", "-2", "--save", str(blend)], tmp_path / "user")
    assert r.returncode == 2                                                # a usage error, before bpy
    assert r.stderr.strip().splitlines()[-1].endswith(
        "--smooth -2 is out of range; accepted: numbers from 0 to 10 degrees (0 = off)")
    assert blend.read_bytes() == before
    out = tmp_path / "smoothed.blend"
    r = run_cli(["bake", "--blend", str(blend), "--smooth", "0.8", "--save", str(out)], tmp_path / "user")
    assert r.returncode == 0, r.stderr
    assert "smoothed within 0.8°" in r.stdout + r.stderr and "jitter" in r.stdout + r.stderr


def test_the_flight_tab_shows_smooth_and_the_jitter(sample):
    from addon.ui.panel import QFLIGHT_PT_flight
    from layout_recorder import draw_panel
    truth, cam = sample
    tab = draw_panel(QFLIGHT_PT_flight, cam)
    props = tab.props()
    assert props["smooth_deg"].value == pytest.approx(1.0) and "°" in props["smooth_deg"].text
    assert "location_tolerance" in props                                 # Smooth's location bound
    assert run("bake", cam) == {"FINISHED"}
    labels = draw_panel(QFLIGHT_PT_flight, cam).labels()
    s = cam.qflight
    assert f"Jitter {s.last_jitter_before:.4f} → {s.last_jitter_after:.4f}°/frame²" in labels
    assert f"Max error {s.last_error_deg:.4f}°, {s.last_time_ms:.0f} ms" in labels
    assert s.last_jitter_after < 0.25 * s.last_jitter_before


def test_the_html_report_shows_the_smoothed_recording(sample, tmp_path):
    from addon.render.report_html import write_report
    truth, cam = sample
    assert run("compare", cam) == {"FINISHED"}
    assert run("export_metrics", cam, filepath=str(tmp_path / "metrics.json"), plots=False) == {"FINISHED"}
    doc = json.loads((tmp_path / "metrics.json").read_text())
    page = open(write_report(str(tmp_path / "report"), doc), encoding="utf-8").read()
    table = page[page.index("<table id=smoothing>"):]
    table = table[:table.index("</table>")]
    s = doc["smoothing"]
    assert f"<td>{s['jitter_before_deg_per_frame2']:.4f}</td><td>{s['jitter_after_deg_per_frame2']:.4f}</td>" in table
    assert f"{s['max_departure_deg']:.3f}° at frame {s['max_departure_frame']:g}" in table
    assert f"<td>240 recorded poses</td><td>{s['rotation_keys']}</td>" in table
