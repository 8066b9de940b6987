"""Operators and properties take their ranges from addon.options; scripts get a refusal, not a clamp."""

import os

import bpy
import pytest
from bpy_extras.io_utils import ExportHelper

from addon import files, options
from addon.blender.animation import twin_marks
from flight_scene import keyed_camera, run


def op_prop(op, name):
    return getattr(bpy.ops.qflight, op).get_rna_type().properties[name]


LIMITS = [("bake", "tolerance_deg", options.TOLERANCE), ("bake", "subframes", options.BAKE_SUBFRAMES),
          ("bake", "ease_in", options.EASE), ("bake", "location_tolerance", options.LOCATION_TOLERANCE),
          ("compare", "subframes", options.COMPARE_SUBFRAMES), ("compare", "margin_deg", options.GIMBAL_MARGIN),
          ("measure", "samples_per_frame", options.MEASURE_SAMPLES),
          ("render_comparison", "panel_width", options.PANEL_SIZE), ("render_comparison", "fps", options.FPS),
          ("render_comparison", "frame_start", options.FRAME), ("add_key", "frame", options.KEY_FRAME)]


def test_limits_come_from_the_options(registered):
    for op, name, r in LIMITS:
        p = op_prop(op, name)
        assert (p.soft_min, p.soft_max) == pytest.approx((r.lo, r.hi)), (op, name)
        assert p.description, (op, name)
    pg = bpy.types.Object.bl_rna.properties["qflight"].fixed_type.properties
    for name, r in (("tolerance_deg", options.TOLERANCE), ("subframes", options.BAKE_SUBFRAMES),
                    ("ease_out", options.EASE), ("location_tolerance", options.LOCATION_TOLERANCE)):
        assert (pg[name].hard_min, pg[name].hard_max) == pytest.approx((r.lo, r.hi)), name


@pytest.fixture
def cam(registered):
    cam = keyed_camera()
    run("capture_keys", cam)
    return cam


@pytest.mark.parametrize("op, kw, message", [
    ("bake", {"tolerance_deg": -1.0}, "Tolerance -1 is out of range; accepted: numbers from 0 to 10 degrees"),
    ("bake", {"tolerance_deg": 1e9}, "Tolerance 1e\\+09 is out of range"),
    ("bake", {"subframes": 100}, "Subframes 100 is out of range; accepted: whole numbers from 1 to 16"),
    ("bake", {"ease_in": 0.9}, "Ease In 0.9 is out of range"),
    ("compare", {"subframes": 0}, "Samples per Frame 0 is out of range"),
    ("compare", {"margin_deg": 90.0}, "Gimbal Margin 90 is out of range"),
    ("measure", {"samples_per_frame": 65}, "Samples per Frame 65 is out of range"),
    ("add_key", {"frame": float("nan")}, "Frame nan is out of range"),
    ("add_key", {"frame": 2e6}, "Frame 2e\\+06 is out of range"),
])
def test_out_of_range_values_are_refused_not_clamped(cam, op, kw, message):
    actions, poses = sorted(a.name for a in bpy.data.actions), [p.frame for p in cam.qflight.keys]
    with pytest.raises(RuntimeError, match=message):
        run(op, cam, **kw)
    assert [p.frame for p in cam.qflight.keys] == poses
    assert not cam.qflight.is_baked and not cam.qflight.comparison and not cam.qflight.last_report
    assert sorted(a.name for a in bpy.data.actions) == actions
    assert twin_marks.COLLECTION not in bpy.data.collections


def test_render_refuses_bad_sizes_rates_and_folders_before_rendering(cam, tmp_path):
    run("compare", cam)
    (tmp_path / "shots").mkdir()
    for kw, message in (({"panel_width": 0}, "Panel Width 0 is out of range"),
                        ({"panel_height": 99999}, "Panel Height 99999 is out of range"),
                        ({"fps": 0.0}, "Frame Rate 0 is out of range"),
                        ({"fps": 1000.0}, "Frame Rate 1000 is out of range"),
                        ({"filepath": str(tmp_path / "shots")}, "is a folder; give a file name inside it"),
                        ({"filepath": str(tmp_path / "clip.mov")}, "must end in .mp4")):
        kw = dict({"filepath": str(tmp_path / "c.mp4"), "frame_start": 1, "frame_end": 2}, **kw)
        with pytest.raises(RuntimeError, match=message):
            run("render_comparison", cam, **kw)
    assert os.listdir(tmp_path) == ["shots"] and os.listdir(tmp_path / "shots") == []
    assert [s.name for s in bpy.data.scenes] == [bpy.context.scene.name]


def test_export_uses_export_helper_and_checks_every_file_first(cam, tmp_path):
    op_cls = bpy.types.QFLIGHT_OT_export_metrics
    assert issubclass(op_cls, ExportHelper) and op_cls.filename_ext == ".json"
    props = op_prop("export_metrics", "filepath"), op_prop("export_metrics", "check_existing")
    assert props[0].subtype == "FILE_PATH" and props[1].default is True
    assert op_prop("export_metrics", "filter_glob").default == "*.json"
    run("compare", cam)
    (tmp_path / "m.csv").mkdir()                         # one of the four files would replace a folder
    with pytest.raises(RuntimeError, match="m.csv: is a folder"):
        run("export_metrics", cam, filepath=str(tmp_path / "m.json"))
    with pytest.raises(RuntimeError, match="File Path: an empty path is no file name"):
        run("export_metrics", cam, filepath="")
    assert os.listdir(tmp_path) == ["m.csv"]
    (tmp_path / "dir").mkdir()
    assert run("export_metrics", cam, filepath=str(tmp_path / "dir")) == {"FINISHED"}
    assert sorted(os.listdir(tmp_path / "dir")) == sorted(
        ["metrics.json", "metrics.csv"] + [f"metrics_{n}.png" for n in files.METRICS_PLOTS])
