"""Comparison results: the metrics document, its CSV table and the plots."""

import csv
import json
import os

import bpy
import numpy as np

from .. import core
from ..core.claims import seed_claims
from ..core.metrics import verdict
from ..render.plots import horizon_tilt_deg, roll_chart, speed_chart, trace_chart
from .compare import TWINS
from ..render.images import save_png

__all__ = ["comparison_document", "write_metrics", "CSV_FIELDS", "PLOTS", "frame_speeds", "world_quaternions",
           "clip_labels", "key_pose_rows", "report_inputs"]

PLOTS = ("speed", "roll", "trace")       # <base>_<name>.png, in the order the report shows them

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
        "twins": {k: dict(metrics[k], verdict=verdict(TWINS[k], metrics[k], euler=(k == "EULER")))
                  for k in metrics},
        "seed_claims": seed_claims(key_quats, metrics),
    }


def write_metrics(doc, evaluated, times, base_path, plots=True):
    """Write ``<base>.json``, ``<base>.csv`` and (optionally) ``<base>_speed.png`` and
    ``<base>_trace.png``. Returns the list of paths written."""
    folder = os.path.dirname(os.path.abspath(base_path))
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"cannot create the folder {folder}: {exc.strerror}") from None
    if not os.access(folder, os.W_OK):
        raise ValueError(f"cannot write to the folder {folder}")
    base = os.path.splitext(os.path.abspath(base_path))[0]
    paths = [base + ".json", base + ".csv"]
    with open(paths[0], "w") as f:
        json.dump(doc, f, indent=2)
    with open(paths[1], "w", newline="") as f:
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
        paths.append(save_png(speed_chart(mid, speeds, labels, kf), base + "_speed.png"))
        tilts = {k: horizon_tilt_deg(q) for k, (q, _, _) in evaluated.items()}
        paths.append(save_png(roll_chart(times, tilts, labels, kf), base + "_roll.png"))
        dirs = {k: core.rotate(q, [0.0, 0.0, -1.0]) for k, (q, _, _) in evaluated.items()}
        paths.append(save_png(trace_chart(dirs, labels, times, kf), base + "_trace.png"))
    return paths


def world_quaternions(objects, times):
    """World orientations (w, x, y, z) that Blender evaluates for each object at ``times``.

    Reads ``matrix_world`` through the depsgraph (parents, constraints, drivers and
    deltas included) after setting the scene to each (sub)frame; the scene's frame is
    put back afterwards. Returns dict name -> (n, 4), each made sign-continuous.
    """
    scene = bpy.context.scene
    keep = scene.frame_current, scene.frame_subframe
    out = {name: np.empty((len(times), 4)) for name in objects}
    try:
        for i, t in enumerate(times):
            f = int(np.floor(t))
            scene.frame_set(f, subframe=float(t - f))
            for name, obj in objects.items():
                out[name][i] = obj.matrix_world.to_quaternion()
    finally:
        scene.frame_set(keep[0], subframe=keep[1])
    return {name: core.make_continuous(q) for name, q in out.items()}


def frame_speeds(twins, first, last):
    """Angular speed of each twin at each whole frame of ``first..last``, °/frame.

    The speed at frame f is the world rotation angle from f − ½ to f + ½ (what the
    camera turns over the frame's own time), so it is the number a viewer of that
    frame of the clip should read. Returns ``(frames (n,), dict kind -> (n,))``.
    """
    frames = np.arange(int(first), int(last) + 1)
    t = np.arange(int(first) - 0.5, int(last) + 1.0)
    q = world_quaternions(twins, t)
    return frames, {k: np.degrees(np.linalg.norm(core.metrics.angular_velocity(q[k], t), axis=1)) for k in twins}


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
    from . import fcurves, flight

    s = obj.qflight
    mode = (s.original_rotation_mode or obj.rotation_mode) if s.is_baked else obj.rotation_mode
    frames, locs, quats, _ = flight.key_poses(obj)
    path, length = fcurves.rotation_path(mode)
    curves = (fcurves.action_fcurves(s.original_action, s.original_slot or None)
              if s.is_baked and s.original_action else fcurves.object_fcurves(obj))
    if len(frames) and any(fc.data_path == path for fc in curves):
        values = np.asarray(fcurves.evaluate_channel(obj, path, length, frames, curves), dtype=np.float64)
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
    return {"key_poses": rows, "speeds": frame_speeds(twins, first, last) if twins else None,
            "clip": {"first": a, "frames": b - a + 1, "fps": fps or r.fps / r.fps_base},
            "labels": {k: labels[k] for k in twins}}
