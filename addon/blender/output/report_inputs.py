"""What the report and the clip show beside the metrics: per-frame speeds, labels, key poses."""

import json

import bpy
import numpy as np

from ... import core
from ..animation import depsgraph
from ..animation.curves import evaluate_channel
from ..animation.bone_target import twin_target
from ..animation.target import target_of
from ..poses.key_list import key_poses
from ..stack.original import user_curves, user_rotation_mode

__all__ = ["frame_speeds", "clip_speeds", "clip_labels", "key_pose_rows", "report_inputs"]


def frame_speeds(twins, first, last, key_range=None):
    """Angular speed of each twin at each whole frame of ``first..last``, °/frame.

    The speed at frame f is the world rotation angle over the frame's own time,
    f − ½ to f + ½, per frame: the number a viewer of that frame of the clip should
    read. With ``key_range = (first key, last key)`` the window is cut to the key range
    (before the first key and after the last the camera holds still), so the frames of
    the first and last key show the speed the camera leaves or reaches them with,
    not half of it. Returns ``(frames (n,), dict kind -> (n,))``.
    """
    frames = np.arange(int(first), int(last) + 1)
    lo, hi = frames - 0.5, frames + 0.5
    if key_range is not None:
        lo, hi = np.clip(lo, *key_range), np.clip(hi, *key_range)
    span = hi - lo
    kinds = list(twins)
    rotations = depsgraph.evaluated_rotations([twin_target(twins[k]) for k in kinds], np.concatenate([lo, hi]))
    out = {}
    for k, (q, _, _) in zip(kinds, rotations):
        turn = np.degrees(core.angle_between(q[:len(frames)], q[len(frames):]))
        out[k] = np.divide(turn, span, out=np.zeros_like(turn), where=span > 1e-9)
    return frames, out


def clip_speeds(twins, first, last, target):
    """The live speed readouts of a clip of ``target``'s ``twins`` (dict kind -> twin) over frames
    ``first..last``: ``(speeds, key_frames)``, as :func:`.clip.compose` takes them (the window cut to
    the key range, :func:`frame_speeds`)."""
    key_frames = sorted(p.frame for p in target.settings.keys)
    key_range = (key_frames[0], key_frames[-1]) if key_frames else None
    return frame_speeds(twins, first, last, key_range), key_frames


def clip_labels(source):
    """kind -> the name each twin goes by in the clip and the report (``source``: the flight's target)."""
    comparison = target_of(source).settings.comparison
    doc = json.loads(comparison) if comparison else {}
    order, smooth = doc.get("euler_order", "XYZ"), doc.get("smoothing", {}).get("smooth_deg")
    return {"EULER": f"Euler {order} (Blender)", "QUATERNION": "Quaternion W/X/Y/Z (Blender)",
            "SLERP": "SLERP (Quaternion Flight)", "SQUAD": "SQUAD (Quaternion Flight)",
            "SMOOTHED": f"Smoothed{f' {smooth:g}°' if smooth else ''} (Quaternion Flight)"}


def key_pose_rows(target):
    """``target``'s key poses in its own rotation mode and units, for the report.

    Where the user keyed the rotation channel of that mode (before any bake), the values
    are those curves at each key time, exactly as keyed (an Euler 370° stays 370°);
    otherwise the key orientations converted: Euler degrees in the mode's order, each
    triple the one closest to the key before (as Blender keys them), the quaternion
    (w, x, y, z), or axis-angle with the angle in degrees.

    Returns ``{"mode": mode, "rows": [(frame, (x, y, z), values), ...]}``.
    """
    mode = user_rotation_mode(target)
    frames, locs, quats, _ = key_poses(target)
    path, length = target.rotation_path(mode)
    curves = user_curves(target)
    if len(frames) and target.own(curves, path):
        values = np.asarray(evaluate_channel(target, path, length, frames, curves), dtype=np.float64)
    elif path == "rotation_euler":
        values = np.empty((len(frames), 3))
        prev = None
        for i, q in enumerate(quats):
            values[i] = prev = core.to_euler(q, mode, prev)
    elif path == "rotation_axis_angle":
        axis, angle = core.to_axis_angle(quats)
        values = np.concatenate([np.asarray(angle)[:, None], axis], axis=1) if len(frames) else np.zeros((0, 4))
    else:
        values = core.make_continuous(quats) if len(frames) else np.zeros((0, 4))
    if path == "rotation_euler":
        values = np.degrees(values)
    elif path == "rotation_axis_angle":
        values = np.concatenate([np.degrees(values[:, :1]), values[:, 1:]], axis=1)
    return {"mode": mode, "rows": [(float(f), tuple(map(float, loc)), tuple(map(float, v)))
                                   for f, loc, v in zip(frames, locs, values)]}


def report_inputs(target, twins, clip_first=None, clip_last=None, fps=None):
    """Everything the HTML report shows beyond the metrics document.

    Per-frame world speeds of each twin over the key range (the same numbers the clip
    prints), the key poses in the user's own units, the twins' names and which scene
    frames the clip shows at what rate (default: first to last key pose, the scene's
    ``fps / fps_base``). Returns keyword arguments of ``render.report_html.write_report``.
    """
    rows = key_pose_rows(target)
    first, last = int(np.floor(rows["rows"][0][0])), int(np.ceil(rows["rows"][-1][0]))
    r = bpy.context.scene.render
    a = first if clip_first is None else int(clip_first)
    b = last if clip_last is None else int(clip_last)
    labels = clip_labels(target)
    key_range = (rows["rows"][0][0], rows["rows"][-1][0])
    return {"key_poses": rows, "speeds": frame_speeds(twins, first, last, key_range) if twins else None,
            "clip": {"first": a, "frames": b - a + 1, "fps": fps or r.fps / r.fps_base},
            "labels": {k: labels[k] for k in twins}}
