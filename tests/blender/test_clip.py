"""qflight.render_comparison: the clip, what it shows, settings restored, farm chunks, bad input."""

import os
import subprocess
import sys

import bpy
import numpy as np
import pytest

from addon.blender.compare import twins as twin_lib
from addon.blender.output import clip
from addon.samples.scenes import build_sample
from clip_frames import clip_frame
from flight_scene import run

PW, PH = 160, 90                                        # small panels keep the tests quick
FRAMES = (34, 40)


def sample_with_twins(name="gimbal_dive"):
    scene, cam = build_sample(name, bpy.context.scene)
    assert run("compare", cam) == {"FINISHED"}
    return scene, cam


def render(cam, path, **kw):
    kw = dict(dict(filepath=str(path), panel_width=PW, panel_height=PH, frame_start=FRAMES[0],
                   frame_end=FRAMES[1], fps=24), **kw)
    return run("render_comparison", cam, **kw)


def settings(scene):
    r = scene.render
    return (scene.camera.name, r.engine, r.filepath, r.resolution_x, r.resolution_y, r.fps,
            r.image_settings.file_format, scene.frame_current, scene.frame_start, scene.frame_end,
            sorted(s.name for s in bpy.data.scenes), bpy.context.window.scene.name)


def panel(frame, index, n=4, speed=False):
    """Pixels of the picture of panel ``index`` (0 Euler, 1 quaternion, 2 SLERP, 3 SQUAD)."""
    x0, y0, x1, y1 = clip.Layout(n, PW, PH, speed).picture(index)
    return frame[y0:y1, x0:x1]


def region(frame, rect):
    x0, y0, x1, y1 = rect
    return frame[y0:y1, x0:x1]


def test_clip_frames_size_fps_and_what_it_shows(registered, tmp_path):
    scene, cam = sample_with_twins()
    out = tmp_path / "clip.mp4"
    before = settings(scene)
    assert render(cam, out) == {"FINISHED"}
    assert settings(scene) == before                          # every setting put back
    mc = bpy.data.movieclips.load(str(out))
    lay = clip.Layout(4, PW, PH)
    assert mc.frame_duration == FRAMES[1] - FRAMES[0] + 1
    assert tuple(mc.size) == (lay.width, lay.height) and mc.fps == 24
    assert lay.width > 2 * PW and lay.height > 2 * PH + lay.title_h      # separators and caption bands
    assert not os.path.exists(tmp_path / "clip_panels")     # intermediate images cleaned up
    # frame 37 (clip frame 4): Euler has swung far off the SQUAD path, SLERP is close to it
    f = clip_frame(str(out), 37 - FRAMES[0] + 1)
    euler, squad, slerp = panel(f, 0), panel(f, 3), panel(f, 2)
    assert np.abs(euler - squad).mean() > 0.05
    assert np.abs(slerp - squad).mean() < np.abs(euler - squad).mean() / 1.5   # SLERP: 8° off
    for i in range(4):                                        # labels are drawn in the caption bands
        assert region(f, lay.label_line(i)).std() > 0.1
    assert f[:lay.title_h].std() > 0.05                       # the title band has text


def test_panels_match_where_the_twins_agree(registered, tmp_path):
    scene, cam = sample_with_twins()
    out = tmp_path / "start.mp4"
    render(cam, out, frame_start=1, frame_end=2)
    f = clip_frame(str(out), 1)                               # the first key pose: all agree
    for i in range(3):
        assert np.abs(panel(f, i) - panel(f, 3)).mean() < 0.025          # H.264 noise only


def test_failure_restores_everything_and_writes_nothing(registered, tmp_path, monkeypatch):
    scene, cam = sample_with_twins()
    before = settings(scene)

    def broken(*a, **k):
        raise RuntimeError("encoder exploded")
    monkeypatch.setattr(clip, "compose", broken)
    with pytest.raises(RuntimeError, match="Rendering failed: encoder exploded"):
        render(cam, tmp_path / "x.mp4")
    assert settings(scene) == before
    assert os.listdir(tmp_path) == []                         # no clip, no partial file, no panels


def test_cancel_restores_everything_and_writes_nothing(registered, tmp_path):
    # What Esc does in the modal operator: stop the step generator, restore the session.
    scene, cam = sample_with_twins()
    before = settings(scene)
    req = clip.ClipRequest(str(tmp_path / "c.mp4"), *FRAMES, panel_width=PW, panel_height=PH)
    session = clip.Session(bpy.context)
    steps = clip.render_steps(scene, twin_lib.twins_of(cam.name), {k: k for k in twin_lib.TWINS}, req)
    next(steps)
    next(steps)                                               # one chunk rendered
    steps.close()
    session.restore(req, success=False)
    assert settings(scene) == before
    assert os.listdir(tmp_path) == []


def test_chunked_farm_render_then_compose_equals_one_shot(registered, tmp_path):
    scene, cam = sample_with_twins()
    one = tmp_path / "one.mp4"
    render(cam, one)
    # farm: save a file with one scene per panel, render chunks in fresh processes that
    # have no Quaternion Flight at all, then compose.
    farm = tmp_path / "farm.mp4"
    twins = twin_lib.twins_of(cam.name)
    req = clip.ClipRequest(str(farm), *FRAMES, panel_width=PW, panel_height=PH, keep_panels=True)
    clip.prepare_panels(scene, twins, req)
    blend = str(tmp_path / "farm.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend, copy=True)
    clip.remove_panels()
    worker = ("import sys, bpy\nbpy.ops.wm.open_mainfile(filepath=sys.argv[1])\n"
              "sc = bpy.data.scenes[sys.argv[2]]\nsc.frame_start, sc.frame_end = int(sys.argv[3]), int(sys.argv[4])\n"
              "bpy.ops.render.render(animation=True, scene=sc.name)\n")
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp_path / "worker_user"))
    for kind in twins:
        for a, b in ((FRAMES[0], 37), (38, FRAMES[1])):
            if bpy.app.binary_path:       # a farm worker: plain blender -b FILE -S SCENE -s A -e B -a
                cmd = [bpy.app.binary_path, "-b", blend, "-S", clip.PANEL_PREFIX + kind.title(),
                       "-s", str(a), "-e", str(b), "-a"]
            else:
                cmd = [sys.executable, "-c", worker, blend, clip.PANEL_PREFIX + kind.title(), str(a), str(b)]
            proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
            assert proc.returncode == 0, proc.stderr[-2000:]
    from addon.blender.output.report_inputs import clip_labels
    labels = clip_labels(cam)
    # Composing at another panel size than the panels were rendered at is refused, writing nothing.
    with pytest.raises(ValueError, match=f"was rendered at {PW}x{PH}, not the clip's {PW + 2}x{PH + 2}"):
        clip.compose(str(farm), list(twins), labels, *FRAMES, PW + 2, PH + 2, 24, "")
    assert not farm.exists()
    clip.compose(str(farm), list(twins), labels, *FRAMES, PW, PH, 24, f"{scene.name}: {cam.name}")
    for f in range(1, FRAMES[1] - FRAMES[0] + 2):
        assert np.abs(clip_frame(str(one), f) - clip_frame(str(farm), f)).max() < 2 / 255


def test_bad_inputs_render_nothing(registered, tmp_path):
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    with bpy.context.temp_override(active_object=cam, object=cam):
        assert not bpy.ops.qflight.render_comparison.poll()     # no twins yet: "run Compare first"
    twins = {}
    with pytest.raises(ValueError, match="no comparison twins: run Compare first"):
        clip.ClipRequest(str(tmp_path / "a.mp4"), 1, 10).validate(twins)
    run("compare", cam)
    with pytest.raises(RuntimeError, match="frame range 40..30 is empty"):
        render(cam, tmp_path / "a.mp4", frame_start=40, frame_end=30)
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(RuntimeError, match="cannot make the file's folder, .*file is a file"):
        render(cam, blocker / "sub" / "a.mp4")
    with pytest.raises(RuntimeError, match="Panel Width 161 is odd"):
        render(cam, tmp_path / "a.mp4", panel_width=161)
    assert sorted(os.listdir(tmp_path)) == ["file"]
    assert [s.name for s in bpy.data.scenes] == [scene.name]


@pytest.mark.parametrize("name", ["gimbal_dive", "barrel_roll", "flythrough", "orbit"])
def test_each_sample_builds_bakes_compares_and_renders(registered, tmp_path, name):
    scene, cam = build_sample(name, bpy.context.scene)
    assert len(cam.qflight.keys) >= (20 if name == "flythrough" else 4)
    assert {"Ground", "Grid"} <= {o.name for o in bpy.data.objects}
    assert run("bake", cam) == {"FINISHED"}
    assert run("compare", cam) == {"FINISHED"}
    first = int(cam.qflight.keys[0].frame)
    out = tmp_path / f"{name}.mp4"
    assert render(cam, out, frame_start=first, frame_end=first + 1, panel_width=64, panel_height=36) == {"FINISHED"}
    assert bpy.data.movieclips.load(str(out)).frame_duration == 2


def test_add_menu_builds_a_sample_scene(registered):
    assert bpy.ops.qflight.add_sample("EXEC_DEFAULT", sample="orbit") == {"FINISHED"}
    scene = bpy.data.scenes["orbit"]
    assert bpy.context.window.scene == scene and scene.camera.qflight.keys
    assert "Subject" in scene.objects
    assert any(getattr(f, "__name__", "") == "menu_func" for f in bpy.types.VIEW3D_MT_add._dyn_ui_initialize())


def test_two_panels_with_live_speed(registered, tmp_path):
    scene, cam = sample_with_twins()
    out = tmp_path / "two.mp4"
    assert render(cam, out, panels={"EULER", "SQUAD"}, show_speed=True) == {"FINISHED"}
    mc = bpy.data.movieclips.load(str(out))
    lay = clip.Layout(2, PW, PH, show_speed=True)
    assert tuple(mc.size) == (lay.width, lay.height) and lay.width < 3 * PW        # side by side
    with pytest.raises(RuntimeError, match="panels must be 2 to 4 of"):
        render(cam, tmp_path / "one.mp4", panels={"SQUAD"})
