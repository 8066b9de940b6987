"""Comparison results: the metrics document, its JSON and CSV files and the PNG plots."""

import csv
import json

import numpy as np

from ... import core, files
from ...core.claims import gimbal_claim, seed_claims
from ...core.verdicts import with_verdicts
from ...render.images import save_png
from ...render.globe import trace_chart
from ...render.plots import horizon_tilt_deg, roll_chart, speed_chart
from ..compare.smoothing import remeasured_smoothing
from ..compare.twins import TWINS

__all__ = ["comparison_document", "remeasured_document", "write_metrics", "check_metrics_path", "CSV_FIELDS",
           "PLOTS"]

PLOTS = files.METRICS_PLOTS      # <base>_<name>.png, in the order the report shows them

# Scalar columns of the CSV, one row per twin; units are in the names.
CSV_FIELDS = ("twin", "object", "peak_speed_deg_per_frame", "peak_speed_frame", "mean_speed_deg_per_frame",
              "rms_acceleration_deg_per_frame2", "max_key_velocity_jump_deg_per_frame", "travelled_deg",
              "geodesic_key_to_key_deg", "user_turn_deg", "travel_ratio", "gimbal_frame_count",
              "max_deviation_from_squad_deg", "mean_deviation_from_squad_deg",
              "max_euler_channel_step_deg", "min_quaternion_norm", "verdict")


def comparison_document(source_name, options, key_frames, key_quats, metrics):
    """The JSON-ready record of one comparison."""
    return {
        "source": source_name,
        "euler_order": options.euler_order,
        "samples_per_frame": options.subframes,
        "gimbal_margin_deg": options.margin_deg,
        "key_frames": [float(f) for f in key_frames],
        "twins": with_verdicts(metrics, TWINS),
        "seed_claims": seed_claims(key_quats, metrics),
    }


def remeasured_document(doc, metrics):
    """``doc`` with new ``metrics`` (kind -> figures): the twins' figures, their verdicts
    and the claims measured on the twins are all replaced, and the Smoothed twin's figures
    against the recording are measured again (:func:`..compare.smoothing.remeasured_smoothing`;
    left out when that twin is gone), so nothing in it is stale."""
    out = dict(doc, twins=with_verdicts(metrics, TWINS), seed_claims=dict(doc["seed_claims"]))
    if "smoothing" in doc:
        figures = remeasured_smoothing(doc)
        if figures is None:
            del out["smoothing"]
        else:
            out["smoothing"] = figures
    out["seed_claims"].pop("gimbal_lock", None)
    g = gimbal_claim(metrics)
    if g is not None:
        out["seed_claims"]["gimbal_lock"] = g
    return out


def check_metrics_path(base_path, plots=True):
    """The paths :func:`write_metrics` would write, checked (``ValueError`` if one cannot be)."""
    return files.metrics_outputs(base_path, "the metrics file", plots)


def write_metrics(doc, evaluated, views, times, base_path, plots=True):
    """Write ``<base>.json``, ``<base>.csv`` and (optionally) the plots ``<base>_speed.png``,
    ``<base>_roll.png`` and ``<base>_trace.png``; ``base_path`` may be a folder (then ``metrics.json``
    etc. inside, :func:`addon.files.metrics_outputs`). ``evaluated`` and ``views`` are what
    :func:`..compare.measure.measure_twins` returns: the speeds are the twins' own, the horizon tilt
    and the view direction those of what each twin's panel sees through (a camera a bone carries).
    Every path is checked before anything is written and each file is written atomically. Returns
    the list of paths written."""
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
            "roll": lambda: roll_chart(times, {k: horizon_tilt_deg(views[k]) for k in evaluated}, labels, kf),
            "trace": lambda: trace_chart({k: core.rotate(views[k], [0.0, 0.0, -1.0]) for k in evaluated},
                                         labels, times, kf),
        }
        for name, path in zip(PLOTS, paths[2:]):
            save_png(charts[name](), path)
    return paths
