"""Every qflight operator, called from a script with EXEC_DEFAULT, refuses each kind of bad value
with one line naming the property, the value and what is accepted, returns CANCELLED and
changes nothing: not bpy.data, not the object's Flight settings, not the scene, not the disk.

Values Blender itself refuses before ``execute`` (a float for an int property, an int
beyond 32 bits, an enum member that does not exist) raise Blender's own TypeError or
ValueError; those are checked to change nothing too.
"""

import json
import math
import os
import re

import bpy
import pytest

from addon import options
from addon.blender.output import clip
from flight_scene import keyed_camera, run

_DATA = ("objects", "actions", "scenes", "collections", "cameras", "images", "meshes", "materials",
         "movieclips", "texts", "worlds")


def listing(folder):
    out = {}
    for root, dirs, names in os.walk(folder):
        for n in dirs + names:
            p = os.path.join(root, n)
            out[os.path.relpath(p, folder)] = (os.path.islink(p), os.path.getsize(p) if os.path.isfile(p) else None)
    return out


def state(obj, folder):
    """What a user could see change: every data-block, the Flight settings, the scene, the files."""
    out = {a: sorted(i.name for i in getattr(bpy.data, a)) for a in _DATA}
    q = obj.qflight
    for p in q.bl_rna.properties:
        if p.identifier in ("last_problems", "last_operation"):   # the Problems box: it shows the refusal
            continue
        v = getattr(q, p.identifier)
        if p.type == "COLLECTION":
            v = [(k.frame, tuple(k.location), tuple(k.rotation)) for k in v]
        elif p.type == "POINTER":
            v = getattr(v, "name", None)
        elif hasattr(v, "__len__") and not isinstance(v, str):
            v = tuple(v)
        out["qflight." + p.identifier] = v
    sc = bpy.context.scene
    r = sc.render
    out["scene"] = (sc.frame_current, sc.frame_subframe, r.fps, r.fps_base, r.resolution_x, r.resolution_y,
                    r.filepath, r.engine, sc.camera and sc.camera.name)
    out["object"] = (obj.rotation_mode, tuple(obj.rotation_euler), tuple(obj.location),
                     obj.animation_data.action.name if obj.animation_data and obj.animation_data.action else None)
    out["files"] = listing(folder)
    return out


def shown(v):
    """How the refusal prints the value the script passed (Blender keeps floats as float32: ±inf stays ±inf)."""
    return f"{float(v):g}" if isinstance(v, float) or math.isinf(v) else str(v)


def refused(obj, folder, op, kw, pattern):
    """``op`` with ``kw`` raises Blender's ERROR report (one line matching ``pattern``) and changes nothing."""
    before = state(obj, folder)
    with pytest.raises(RuntimeError) as err:
        run(op, obj, **kw)
    lines = str(err.value).strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in str(err.value), (op, kw, lines)
    assert re.search(pattern, lines[0]), (op, kw, lines[0])
    assert state(obj, folder) == before, (op, kw)


def blender_refuses(obj, folder, op, kw):
    before = state(obj, folder)
    with pytest.raises((TypeError, ValueError), match="Converting py args to operator properties"):
        run(op, obj, **kw)
    assert state(obj, folder) == before, (op, kw)


# (operator, property, range, label the refusal names): the ranges are addon.options'.
NUMBERS = [("bake", "tolerance_deg", options.TOLERANCE, "Tolerance"),
           ("bake", "subframes", options.BAKE_SUBFRAMES, "Subframes"),
           ("bake", "ease_in", options.EASE, "Ease In"), ("bake", "ease_out", options.EASE, "Ease Out"),
           ("bake", "location_tolerance", options.LOCATION_TOLERANCE, "Location Tolerance"),
           ("compare", "subframes", options.COMPARE_SUBFRAMES, "Samples per Frame"),
           ("compare", "margin_deg", options.GIMBAL_MARGIN, "Gimbal Margin"),
           ("measure", "samples_per_frame", options.MEASURE_SAMPLES, "Samples per Frame"),
           ("add_key", "frame", options.KEY_FRAME, "Frame"),
           ("render_comparison", "panel_width", options.PANEL_SIZE, "Panel Width"),
           ("render_comparison", "panel_height", options.PANEL_SIZE, "Panel Height"),
           ("render_comparison", "fps", options.FPS, "Frame Rate"),
           ("render_comparison", "frame_start", options.FRAME, "frame range start"),
           ("render_comparison", "frame_end", options.FRAME, "frame range end")]


@pytest.fixture
def scene(registered, tmp_path):
    cam = keyed_camera()
    run("capture_keys", cam)
    run("compare", cam)
    (tmp_path / "folder").mkdir()
    (tmp_path / "file.txt").write_text("the user's")
    (tmp_path / "real.json").write_text("the user's")
    os.symlink(tmp_path / "nowhere.mp4", tmp_path / "dangling.mp4")
    os.symlink(tmp_path / "nowhere.json", tmp_path / "dangling.json")
    os.symlink(tmp_path / "folder", tmp_path / "linked.mp4")
    return cam, tmp_path


def _kw(op, tmp_path, **kw):
    base = {"render_comparison": {"filepath": str(tmp_path / "c.mp4"), "frame_start": 1, "frame_end": 2,
                                  "panel_width": 32, "panel_height": 18},
            "export_metrics": {"filepath": str(tmp_path / "m.json")}}.get(op, {})
    return dict(base, **kw)


def test_numbers_out_of_range_nan_and_inf_are_refused(scene):
    cam, d = scene
    for op, prop, r, label in NUMBERS:
        below = r.lo - (1 if r.kind is int else 0.5)
        above = r.hi + 1 if r.kind is int else r.hi * 2 + 1
        bad = [below, above] + ([] if r.kind is int else [math.nan, math.inf, -math.inf])
        for v in bad:
            refused(cam, d, op, _kw(op, d, **{prop: v}),
                    "^" + re.escape(f"Error: {label} {shown(v)} is out of range; accepted: {r.accepted}") + "$")
        if r.kind is int:                      # Blender's own refusals, before execute
            for v in (1.5, math.nan, 2 ** 31):
                blender_refuses(cam, d, op, _kw(op, d, **{prop: v}))
    refused(cam, d, "render_comparison", _kw("render_comparison", d, panel_width=34 + 1),
            r"^Error: Panel Width 35 is odd \(H.264 needs even sizes\); accepted: even numbers from 16 to 4096 pixels$")
    refused(cam, d, "render_comparison", _kw("render_comparison", d, frame_start=5, frame_end=4),
            r"^Error: frame range 5..4 is empty: the end comes before the start$")


def test_list_indices_name_the_index_and_the_accepted_ones(scene):
    cam, d = scene
    n = len(cam.qflight.keys)
    for op in ("remove_key", "jump_to_key"):
        for v in (-2, n, 1000):
            refused(cam, d, op, {"index": v}, rf"^Error: Index {v} is out of range; accepted: -1 \(the active key "
                                              rf"pose\) or whole numbers from 0 to {n - 1}$")
        blender_refuses(cam, d, op, {"index": 2 ** 31})


def test_paths_are_refused_before_any_work(scene):
    cam, d = scene
    cases = [("", "an empty path is no file name"), ("   ", "an empty path is no file name"),
             ("\t", "an empty path is no file name"),
             ("//x{ext}", "'//' means the .blend file's folder, and this file is not saved yet"),
             (f"{d}/folder", "is a folder; give a file name inside it"),
             (f"{d}/file.txt/x{{ext}}", f"cannot make the file's folder, {d}/file.txt is a file"),
             (f"{d}/dangling{{ext}}", f"is a dangling link (to {d}/nowhere{{ext}}); remove it"),
             (f"{d}/x.txt", "must end in {ext}"), ("-", "must end in {ext}"),
             (f"{d}/{'n' * 300}{{ext}}", "bytes long; accepted: at most 255")]
    if os.geteuid() == 0:
        cases.append(("/proc/x{ext}", "the folder /proc is not writable"))
    for op, label, ext in (("render_comparison", "Output", ".mp4"), ("export_metrics", "File Path", ".json"),
                           ("compose_prepared", "Output", ".mp4")):
        for path, why in cases:
            if op == "export_metrics" and path == f"{d}/folder":
                path, why = f"{d}/m.json", f"{d}/m_roll.png: is a folder"     # a folder there gets metrics.* inside
                (d / "m_roll.png").mkdir(exist_ok=True)
            path = path.format(ext=ext)
            refused(cam, d, op, _kw(op, d, filepath=path), f"^Error: {re.escape(label)}\\b.*{re.escape(why.format(ext=ext))}")
    refused(cam, d, "render_comparison", _kw("render_comparison", d, filepath=f"{d}/linked.mp4"),
            "is a folder; give a file name inside it")
    for panels in (set(), {"EULER"}):
        refused(cam, d, "render_comparison", _kw("render_comparison", d, panels=panels),
                "panels must be 2 to 4 of euler, quaternion, slerp, squad, got ")


def test_unknown_enum_members_change_nothing(scene):
    cam, d = scene
    for op, prop in (("bake", "method"), ("bake", "timing"), ("bake", "location_interpolation"),
                     ("measure", "method"), ("compare", "euler_order"), ("add_key", "source"),
                     ("render_comparison", "engine"), ("render_comparison", "panels")):
        for v in ("FOO", "", "squad" if prop == "method" else "xyz"):
            blender_refuses(cam, d, op, _kw(op, d, **{prop: {v} if prop == "panels" else v}))
    before = state(cam, d)
    with pytest.raises(TypeError):
        run("add_sample", cam, sample="nowhere")
    assert state(cam, d) == before


def test_compose_prepared_frames_are_checked_against_the_options(scene):
    cam, d = scene
    from addon.blender.compare import twins as twin_lib
    clip.prepare_panels(bpy.context.scene, twin_lib.twins_of(cam.name),
                        clip.ClipRequest(str(d / "c.mp4"), 1, 2, "BLENDER_WORKBENCH", 32, 18, 24, "t"))
    for prop, label in (("frame_start", "the frame range start"), ("frame_end", "the frame range end")):
        for v in (options.FRAME.lo - 1, options.FRAME.hi + 1):
            refused(cam, d, "compose_prepared", {"filepath": str(d / "c.mp4"), prop: v},
                    "^" + re.escape(f"Error: {label} {v} is out of range; accepted: {options.FRAME.accepted}") + "$")


def test_an_output_through_a_link_replaces_the_linked_file_and_keeps_the_link(scene):
    cam, d = scene
    os.symlink(d / "real.json", d / "link.json")
    assert run("export_metrics", cam, filepath=str(d / "link.json"), plots=False) == {"FINISHED"}
    assert os.path.islink(d / "link.json") and os.readlink(d / "link.json") == str(d / "real.json")
    assert json.loads((d / "real.json").read_text())["twins"]           # the new metrics, through the link


def test_a_comparison_twin_is_not_a_flight_to_edit(scene):
    cam, d = scene
    from addon.blender.compare import twins as twin_lib
    twin = twin_lib.twins_of(cam.name)["SQUAD"]
    before = state(cam, d), state(twin, d)
    for op in ("bake", "capture_keys", "add_key"):
        with pytest.raises(RuntimeError, match=rf"^Error: '{twin.name}' is a comparison twin of '{cam.name}': "
                                               rf"select '{cam.name}' itself \(Remove Comparison deletes the twins\)\n?$"):
            run(op, twin)
    assert (state(cam, d), state(twin, d)) == before


def test_a_linked_object_is_refused_by_every_operator_that_edits_it(registered, tmp_path):
    cam = keyed_camera()
    run("capture_keys", cam)
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "lib.blend"), copy=True)
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(str(tmp_path / "lib.blend"), link=True) as (_, dst):
        dst.objects = ["Cam"]
    linked = dst.objects[0]
    bpy.context.scene.collection.objects.link(linked)
    for op, kw in (("capture_keys", {}), ("add_key", {}), ("remove_key", {"index": 0}), ("bake", {}),
                   ("compare", {})):
        refused(linked, tmp_path, op, kw, "^Error: 'Cam' is linked from a library and cannot be edited: make it "
                                          "local first$")
