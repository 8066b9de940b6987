"""What the clip prints and where: frame number and timecode, caption bands beside the
pictures, separators, the live speed readout and its cursor, frame rates, negative frames.

Texts are checked against references the test renders itself with Blender's own text
strips (the strings computed here, independently), speeds against the test's own
numpy on depsgraph world matrices.
"""

import os
import re
import tempfile

import bpy
import numpy as np
import pytest

from addon.blender.compare import twins as twin_lib
from addon.blender.output import captions, clip
from addon.render import layout
from addon.blender.output.vse import V5, add_text, set_png, strips_of
from addon.samples.scenes import build_sample
from clip_frames import clip_frame
from flight_scene import run

PW, PH = 160, 90


def sample_with_twins():
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    assert run("compare", cam) == {"FINISHED"}
    return scene, cam


def render(cam, path, first, last, **kw):
    return run("render_comparison", cam, filepath=str(path), panel_width=PW, panel_height=PH,
               frame_start=first, frame_end=last, **kw)


def region(frame, rect):
    x0, y0, x1, y1 = rect
    return frame[y0:y1, x0:x1]


def own_timecode(frame, fps, fps_base):
    """HH:MM:SS of the frame's time on the scene clock, then the frame within that second."""
    rate = fps / fps_base
    t = abs(frame) / rate
    whole = int(np.floor(t + 1e-9))
    ff = int(np.floor((t - whole) * rate + 1e-6))
    sign = "-" if frame < 0 else ""
    return f"{sign}{whole // 3600:02d}:{whole // 60 % 60:02d}:{whole % 60:02d}:{ff:02d}"


def title_reference(lay, text):
    """The title band's right end as it looks with ``text`` printed there (own render)."""
    sc = bpy.data.scenes.new("qf_reference")
    try:
        sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = lay.width, lay.height, 100
        sc.view_settings.view_transform = "Standard"
        sc.frame_start = sc.frame_end = 1
        strips = strips_of(sc)
        kw = {"length": 1} if V5 else {"frame_end": 2}
        bg = strips.new_effect(name="bg", type="COLOR", channel=1, frame_start=1, **kw)
        bg.color = layout.BAND[:3]
        add_text(sc, "t", text, 2, 1, 1, *lay.norm(lay.width - lay.line // 2, lay.title_h / 2), lay.font,
                 box=None, anchor="RIGHT")
        out = tempfile.mkdtemp(prefix="qf_ref_")
        set_png(sc, os.path.join(out, "r_"))
        bpy.ops.render.render(animation=True, scene=sc.name)
        img = bpy.data.images.load(os.path.join(out, "r_0001.png"))
        px = np.empty(lay.width * lay.height * 4, dtype=np.float32)
        img.pixels.foreach_get(px)
        bpy.data.images.remove(img)
        return title_end(lay, px.reshape(lay.height, lay.width, 4)[::-1, :, :3])
    finally:
        bpy.data.scenes.remove(sc)


def title_end(lay, frame):
    return frame[2:lay.title_h - 2, lay.width // 3:]


def assert_title_reads(lay, frame, text, wrong):
    """The title band shows ``text`` and none of the ``wrong`` strings."""
    shown = title_end(lay, frame)
    assert shown.std() > 0.05                                     # there is text at all
    ref = title_reference(lay, text)
    assert np.abs(shown - ref).mean() < 0.02, text
    for w in wrong:                                               # where the two texts differ,
        other = title_reference(lay, w)                           # the clip looks like the right one
        mask = np.abs(ref - other).max(axis=2) > 0.25
        d_right, d_wrong = np.abs(shown - ref)[mask].mean(), np.abs(shown - other)[mask].mean()
        assert d_right < 0.4 * d_wrong, (text, w, d_right, d_wrong)


def test_frame_number_and_timecode_follow_the_scene_frame_rate(registered, tmp_path):
    scene, cam = sample_with_twins()
    scene.render.fps, scene.render.fps_base = 30, 1.001            # 29.97 fps (NTSC)
    out = tmp_path / "ntsc.mp4"
    assert render(cam, out, 28, 31, panels={"EULER", "SQUAD"}) == {"FINISHED"}
    mc = bpy.data.movieclips.load(str(out))
    assert mc.frame_duration == 4
    assert mc.fps == pytest.approx(30 / 1.001, abs=1e-3)
    lay = clip.Layout(2, PW, PH)
    for f in (29, 30):                                            # either side of the first second
        text = f"Frame {f}   {own_timecode(f, 30, 1.001)}"
        wrong = [f"Frame {f + 1}   {own_timecode(f + 1, 30, 1.001)}", f"Frame {f}   {own_timecode(f, 24, 1.0)}"]
        assert_title_reads(lay, clip_frame(str(out), f - 28 + 1), text, wrong)


def test_negative_frames_and_frame_zero(registered, tmp_path):
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    for pose in cam.qflight.keys:                                 # the flight starts at frame -9
        pose.frame -= 10
    assert run("compare", cam) == {"FINISHED"}
    out = tmp_path / "neg.mp4"
    assert render(cam, out, -3, 2, panels={"SLERP", "SQUAD"}, fps=24) == {"FINISHED"}
    assert bpy.data.movieclips.load(str(out)).frame_duration == 6
    lay = clip.Layout(2, PW, PH)
    frames = {f: clip_frame(str(out), f + 4) for f in (-3, -2, 0, 1, 2)}
    assert_title_reads(lay, frames[-3], "Frame -3   -00:00:00:03", ["Frame -2   -00:00:00:02", "Frame 3   00:00:00:03"])
    assert_title_reads(lay, frames[0], "Frame 0   00:00:00:00", ["Frame 1   00:00:00:01"])
    pic = {f: region(v, lay.picture(1)) for f, v in frames.items()}
    steps = [np.abs(pic[b] - pic[a]).mean() for a, b in ((-3, -2), (-2, 0), (0, 1), (1, 2))]
    assert min(steps) > 0.003, steps                              # every frame its own pose: it moves


def test_pictures_uncovered_captions_below_separators_between(registered, tmp_path):
    scene, cam = sample_with_twins()
    out = tmp_path / "c.mp4"
    assert render(cam, out, 36, 38, fps=24, keep_panels=True, show_speed=True) == {"FINISHED"}
    lay = clip.Layout(4, PW, PH, show_speed=True)
    f = clip_frame(str(out), 2)                                   # scene frame 37
    for i, kind in enumerate(twin_lib.TWINS):
        img = bpy.data.images.load(clip.panel_file(str(out), kind, 37))
        px = np.empty(PW * PH * 4, dtype=np.float32)
        img.pixels.foreach_get(px)
        own = px.reshape(PH, PW, 4)[::-1, :, :3]
        diff = np.abs(region(f, lay.picture(i)) - own)
        assert diff.mean() < 0.02 and np.percentile(diff, 99) < 0.15, kind   # codec noise only: nothing on top
        x0, y0, x1, y1 = lay.caption(i)
        assert y0 >= lay.picture(i)[3] and region(f, lay.label_line(i)).std() > 0.1    # the label below
        band = region(f, (x0, y0, x1, y1))
        assert np.median(band) < 0.15                             # a dark band, not picture
    for x0, y0, x1, y1 in lay.separators():                       # grey lines between everything
        cx, cy = (x0 + x1) // 2, (y0 + y1) // 2
        inner = f[cy - 1:cy + 1, 8:-8] if x1 - x0 > y1 - y0 else f[8:-8, cx - 1:cx + 1]
        if inner.size:
            assert np.abs(inner - np.array(layout.SEPARATOR[:3])).mean() < 0.06


def own_speed(obj, frame):
    """Rotation angle (°) of obj's world matrix from frame − ½ to frame + ½ (own numpy)."""
    sc = bpy.context.scene
    mats = []
    for t in (frame - 0.5, frame + 0.5):
        sc.frame_set(int(np.floor(t)), subframe=float(t - np.floor(t)))
        m = np.array(obj.matrix_world)[:3, :3]
        mats.append(m / np.linalg.norm(m, axis=0))
    r = mats[1] @ mats[0].T
    return np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1)))


def test_live_speed_readout_numbers_and_cursor(registered, tmp_path, monkeypatch):
    scene, cam = sample_with_twins()
    texts, real = {}, captions.add_text

    def spy(sc, name, text, *a, **k):                            # what each text strip says
        texts[name] = text
        return real(sc, name, text, *a, **k)
    monkeypatch.setattr(captions, "add_text", spy)
    out = tmp_path / "speed.mp4"
    first, last = 34, 40
    assert render(cam, out, first, last, fps=24, show_speed=True, panels={"EULER", "SQUAD"}) == {"FINISHED"}
    twins = twin_lib.twins_of(cam.name)
    shown = {}
    for kind in ("EULER", "SQUAD"):
        for j, f in enumerate(range(first, last + 1)):
            m = re.fullmatch(r"(\d+\.\d\d)°/frame", texts[f"speed_{kind}_{j}"])
            shown[kind, f] = float(m.group(1))
            assert shown[kind, f] == pytest.approx(own_speed(twins[kind], f), abs=0.006), (kind, f)
    assert shown["EULER", 37] > 2 * shown["SQUAD", 37]            # the gimbal swing, as printed
    lay = clip.Layout(2, PW, PH, show_speed=True)
    xs = []
    for j in (1, 4, 7):                                           # first, middle, last clip frame
        f = clip_frame(str(out), j)
        tx0, ty0, tx1, ty1 = lay.trace(0)
        strip = region(f, (tx0 - 2, ty0, tx1 + 2, ty1)).mean(axis=0)
        xs.append(tx0 - 2 + int(np.argmax(strip[:, 0] + strip[:, 1] - 2 * strip[:, 2])))    # yellow cursor
        sx0, sy0, sx1, sy1 = lay.speed_line(0)
        assert region(f, (tx1, sy0, sx1, sy1)).std() > 0.08        # the readout is printed
    tx0, _, tx1, _ = lay.trace(0)
    assert abs(xs[0] - tx0) <= 3 and abs(xs[2] - (tx1 - 1)) <= 3 and abs(xs[1] - (tx0 + tx1) / 2) <= 3, xs


def test_speed_traces_tick_the_key_frames(registered, tmp_path):
    scene, cam = sample_with_twins()                              # a key pose at frame 25
    out = tmp_path / "keys.mp4"
    assert render(cam, out, 21, 29, fps=24, show_speed=True, panels={"EULER", "SQUAD"}) == {"FINISHED"}
    lay = clip.Layout(2, PW, PH, show_speed=True)
    f = clip_frame(str(out), 9)                                   # cursor at the far right, frame 29
    for i in range(2):
        tx0, ty0, tx1, ty1 = lay.trace(i)
        trace = region(f, (tx0, ty0, tx1, ty1))
        grey = (np.abs(trace - 0.5) < 0.12).all(axis=2).mean(axis=0)          # share of grey per column
        x_key = int(np.argmax(grey))
        assert grey[x_key] > 0.5                                  # one tick, most of the trace's height
        assert abs(x_key - (tx1 - tx0 - 1) / 2) <= 2             # at frame 25, halfway from 21 to 29
        far = np.abs(np.arange(len(grey)) - x_key) > 3
        assert grey[far].max() < 0.35                             # nowhere else (the baseline row: 0.1)
