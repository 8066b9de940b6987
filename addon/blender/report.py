"""Comparison results: the metrics document, its CSV table and the plots."""

import csv
import json

import bpy
import numpy as np

from .. import core, files
from ..core.claims import gimbal_claim, seed_claims
from ..core.verdicts import with_verdicts
from ..render.plots import horizon_tilt_deg, roll_chart, speed_chart, trace_chart
from .compare import TWINS
from . import world
from ..render.images import save_png

__all__ = ["comparison_document", "remeasured_document", "write_metrics", "check_metrics_path", "CSV_FIELDS",
           "PLOTS", "frame_speeds", "clip_labels", "key_pose_rows", "report_inputs"]

PLOTS = files.METRICS_PLOTS      # <base>_<name>.png, in the order the report shows them

# Scalar columns of the CSV, one row per twin; units are in the names.
CSV_FIELDS = ("twin", "object", "peak_speed_deg_per_frame", "peak_speed_frame", "mean_speed_deg_per_frame",
              "rms_acceleration_deg_per_frame2", "max_key_velocity_jump_deg_per_frame", "travelled_deg",
              "geodesic_key_to_key_deg", "travel_ratio", "gimbal_frame_count",
              "max_deviation_from_squad_deg", "mean_deviation_from_squad_deg",
              "max_euler_channel_step_deg", "min_quaternion_norm", "verdict")


def comparison_document(source_name, request, key_frames, key_quats, metrics):
    """The JSON-ready record of one comparison."""
    return {
        "source": source_name,
        "euler_order": request.euler_order,
        "samples_per_frame": request.subframes,
        "gimbal_margin_deg": request.margin_deg,
        "key_frames": [float(f) for f in key_frames],
        "twins": with_verdicts(metrics, TWINS),
        "seed_claims": seed_claims(key_quats, metrics),
    }


def remeasured_document(doc, metrics):
    """``doc`` with new ``metrics`` (kind -> figures): the twins' figures, their verdicts
    and the claims measured on the twins are all replaced, so nothing in it is stale."""
    out = dict(doc, twins=with_verdicts(metrics, TWINS), seed_claims=dict(doc["seed_claims"]))
    out["seed_claims"].pop("gimbal_lock", None)
    g = gimbal_claim(metrics)
    if g is not None:
        out["seed_claims"]["gimbal_lock"] = g
    return out


def check_metrics_path(base_path, plots=True):
    """The paths :func:`write_metrics` would write, checked (``ValueError`` if one cannot be)."""
    return files.metrics_outputs(base_path, "the metrics file", plots)


def write_metrics(doc, evaluated, times, base_path, plots=True):
    """Write ``<base>.json``, ``<base>.csv`` and (optionally) ``<base>_speed.png`` and
    ``<base>_trace.png``; ``base_path`` may be a folder (then ``metrics.json`` etc. inside,
    :func:`addon.files.metrics_outputs`). Every path is checked before anything is written
    and each file is written atomically. Returns the list of paths written."""
    paths = check_metrics_path(base_path, plots)
    files.write_text(paths[0], json.dumps(doc, indent=2))
    with files.atomic_open(paths[1], "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        for kind, m in doc["twins"].items():
            w.writerow(dict(m, twin=kind, object=m["name"]))
    if plots:
        labels = {k: TWINS[k] for k in evaluated}
        kf = doc["key_frames"]
        mid = 0.5 * (times[1:] + times[:-1])
        speeds = {k: np.degrees(np.linalg.norm(core.metrics.angular_velocity(q, times), axis=1))
                  for k, (q, _, _) in evaluated.items()}
        charts = {
            "speed": lambda: speed_chart(mid, speeds, labels, kf),
            "roll": lambda: roll_chart(times, {k: horizon_tilt_deg(q) for k, (q, _, _) in evaluated.items()},
                                       labels, kf),
            "trace": lambda: trace_chart({k: core.rotate(q, [0.0, 0.0, -1.0]) for k, (q, _, _) in evaluated.items()},
                                         labels, times, kf),
        }
        for name, path in zip(PLOTS, paths[2:]):
            save_png(charts[name](), path)
    return paths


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
    rotations = world.evaluated_rotations([twins[k] for k in kinds], np.concatenate([lo, hi]))
    out = {}
    for k, (q, _, _) in zip(kinds, rotations):
        turn = np.degrees(core.angle_between(q[:len(frames)], q[len(frames):]))
        out[k] = np.divide(turn, span, out=np.zeros_like(turn), where=span > 1e-9)
    return frames, out


def clip_labels(source):
    """kind -> the name each twin goes by in the clip and the report."""
    order = "XYZ"
    if source.qflight.comparison:
        order = json.loads(source.qflight.comparison).get("euler_order", order)
    return {"EULER": f"Euler {order} (Blender)", "QUATERNION": "Quaternion W/X/Y/Z (Blender)",
            "SLERP": "SLERP (Quaternion Flight)", "SQUAD": "SQUAD (Quaternion Flight)"}


def key_pose_rows(obj):
    """``obj``'s key poses in its own rotation mode and units, for the report.

    Where the user keyed the rotation channel of that mode (before any bake), the values
    are those curves at each key time, exactly as keyed (an Euler 370° stays 370°);
    otherwise the key orientations converted: Euler degrees in the mode's order, each
    triple the one closest to the key before (as Blender keys them), the quaternion
    (w, x, y, z), or axis-angle with the angle in degrees.

    Returns ``{"mode": mode, "rows": [(frame, (x, y, z), values), ...]}``.
    """
    from . import channels, fcurves, flight

    s = obj.qflight
    mode = (s.original_rotation_mode or obj.rotation_mode) if s.is_baked else obj.rotation_mode
    frames, locs, quats, _ = flight.key_poses(obj)
    path, length = fcurves.rotation_path(mode)
    curves = (fcurves.action_fcurves(s.original_action, s.original_slot or None)
              if s.is_baked and s.original_action else fcurves.object_fcurves(obj))
    if len(frames) and any(fc.data_path == path for fc in curves):
        values = np.asarray(channels.evaluate_channel(obj, path, length, frames, curves), dtype=np.float64)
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


def report_inputs(obj, twins, clip_first=None, clip_last=None, fps=None):
    """Everything the HTML report shows beyond the metrics document.

    Per-frame world speeds of each twin over the key range (the same numbers the clip
    prints), the key poses in the user's own units, the twins' names and which scene
    frames the clip shows at what rate (default: first to last key pose, the scene's
    ``fps / fps_base``). Returns keyword arguments of ``render.report_html.write_report``.
    """
    rows = key_pose_rows(obj)
    first, last = int(np.floor(rows["rows"][0][0])), int(np.ceil(rows["rows"][-1][0]))
    r = bpy.context.scene.render
    a = first if clip_first is None else int(clip_first)
    b = last if clip_last is None else int(clip_last)
    labels = clip_labels(obj)
    key_range = (rows["rows"][0][0], rows["rows"][-1][0])
    return {"key_poses": rows, "speeds": frame_speeds(twins, first, last, key_range) if twins else None,
            "clip": {"first": a, "frames": b - a + 1, "fps": fps or r.fps / r.fps_base},
            "labels": {k: labels[k] for k in twins}}
