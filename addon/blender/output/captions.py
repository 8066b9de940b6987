"""The sequencer strips of a comparison clip: pictures, captions, frame number and
timecode, live speed readouts and cursors (laid out by :class:`addon.render.layout.Layout`).

Every text is a text strip in Blender's own font; the frame number, timecode and speed
readouts are one strip per frame; each cursor is one image strip whose position is keyed
(LINEAR, first to last frame) along its speed trace.
"""

import os

import bpy

from ...problems import Refused, refusal
from ...render.images import save_png
from ...render.raster import Canvas
from ..animation.actions import ensure_action
from ..animation.keyframes import write_channels
from .vse import add_image, add_text

__all__ = ["compose_strips", "frame_file", "timecode"]


def frame_file(frame):
    """File name of one panel image, as Blender names animation frames (``f_-0003.png``)."""
    return f"f_{frame:04d}.png" if frame >= 0 else f"f_-{-frame:04d}.png"


def timecode(frame, fps, fps_base=1.0):
    """Blender's own SMPTE timecode of a scene frame (what its timeline shows)."""
    return bpy.utils.smpte_from_frame(frame, fps=fps, fps_base=fps_base)


def compose_strips(sc, lay, folders, work, kinds, labels, frames, title, speeds, key_frames=()):
    """Fill the compose scene ``sc``: background, pictures, captions, frame number and
    timecode, and with ``speeds`` the readouts and keyed cursors.

    ``folders``: each kind's panel image folder; ``work``: a folder for the background
    and cursor images; ``key_frames`` are ticked on the speed traces.
    """
    n, size = len(frames), lay.font
    sp_frames, sp = (None, None) if speeds is None else (list(speeds[0]), speeds[1])
    if sp_frames is not None and sp_frames[:1] + sp_frames[-1:] != frames[:1] + frames[-1:]:
        raise Refused([refusal(f"speeds cover frames {sp_frames[0]}-{sp_frames[-1]}, the clip {frames[0]}-{frames[-1]}",
                               f"frames {sp_frames[0]}-{sp_frames[-1]}", f"frames {frames[0]}-{frames[-1]}")])
    bg, ends = lay.background(kinds, sp, sp_frames, key_frames)
    add_image(sc, "background", save_png(bg, os.path.join(work, "background.png")), 1, 1,
              lay.width / 2, lay.height / 2).frame_final_duration = n
    for i, kind in enumerate(kinds):
        x0, y0, x1, y1 = lay.picture(i)
        d = folders[i]
        add_image(sc, kind, os.path.join(d, frame_file(frames[0])), 2 + i, 1, (x0 + x1) / 2, (y0 + y1) / 2,
                  [frame_file(f) for f in frames[1:]])
        lx0, ly0, lx1, ly1 = lay.label_line(i)
        text = labels[kind]
        if len(text) * 0.6 * size > lx1 - lx0 - 1.5 * lay.line:          # too wide: the short name
            text = text.split(" (")[0]
        add_text(sc, "label_" + kind, text, 10 + i, 1, n, *lay.norm(lx0 + lay.line, (ly0 + ly1) / 2),
                 size, box=None, anchor="LEFT")
        if sp is None:
            continue
        sx0, sy0, sx1, sy1 = lay.speed_line(i)
        for j, v in enumerate(sp[kind]):
            add_text(sc, f"speed_{kind}_{j}", f"{v:.2f}°/frame", 20 + i, 1 + j, 1,
                     *lay.norm(sx1 - lay.line // 2, (sy0 + sy1) / 2), size, box=None, anchor="RIGHT")
        tx0, ty0, tx1, ty1 = lay.trace(i)
        cursor = Canvas(2, ty1 - ty0 + 2, (1.0, 0.9, 0.2, 1.0))
        c = add_image(sc, "cursor_" + kind, save_png(cursor, os.path.join(work, "cursor.png")), 30 + i, 1,
                      ends[kind][0], (ty0 + ty1) / 2)
        c.frame_final_duration = n
        x_first, x_last = (e - lay.width / 2 for e in ends[kind])
        keys = [1, n] if n > 1 else [1]
        ensure_action(sc, "QF Compose Cursors")
        write_channels(sc, c.transform.path_from_id("offset_x"), keys,
                               [[x_first], [x_last]][:len(keys)], group="Cursor")
    tcx, tcy = lay.norm(lay.width - lay.line // 2, lay.title_h / 2)
    for j, f in enumerate(frames):
        add_text(sc, f"frame_{j}", f"Frame {f}   {timecode(f, sc.render.fps, sc.render.fps_base)}", 40, 1 + j, 1,
                 tcx, tcy, size, box=None, anchor="RIGHT")
    budget = lay.width * 0.55 / max(len(title), 1) / 0.55
    add_text(sc, "title", title, 41, 1, n, *lay.norm(lay.line // 2, lay.title_h / 2),
             max(8, min(size, int(budget))), box=None, anchor="LEFT")
