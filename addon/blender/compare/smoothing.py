"""Compare a smoothed flight with the recording itself (the target's Smooth above 0).

With a recording (a key pose on every frame), the SLERP twin *is* the recording: it passes
through every recorded pose, SLERP between them. :func:`compare_smoothing` adds one more
twin, "Smoothed", baked with the target's Smooth, and measures both on what the
depsgraph evaluates: the jitter (RMS angular acceleration at the recorded frames) before
and after, the largest departure of the smoothed flight from the recording (on the
comparison's sample grid) and the smoothed flight's key count. Export measures them again
(:func:`remeasured_smoothing`), as it does the other twins.
"""

import bpy
import numpy as np

from ... import core
from ...core.smoothing import rms_angular_acceleration
from ...operation_options import BakeOptions
from ..animation.bone_target import twin_target
from ..animation.twin_marks import COLLECTION, twins_in, twin_kind
from ..bake.bake import bake
from ..poses.key_list import key_poses
from .measure import evaluate_twins
from .twins import SMOOTHED, copy_object, panel_twins

__all__ = ["SMOOTHED", "compare_smoothing", "measure_smoothing", "remeasured_smoothing", "smoothing_sentence"]


def compare_smoothing(target, recording_twin, options):
    """Build the Smoothed twin of ``target`` beside ``recording_twin`` (its SLERP twin, an object)
    and measure both. ``options``: the comparison's
    (:class:`addon.operation_options.CompareOptions`). Returns a dict of figures (JSON-ready)."""
    s = target.settings
    for old in [o for o in twins_in(target.name) if twin_kind(o) == SMOOTHED]:
        bpy.data.objects.remove(old)
    twin = copy_object(target, SMOOTHED, "Smoothed", bpy.data.collections[COLLECTION])
    bake(twin, BakeOptions(method="SLERP", smooth_deg=s.smooth_deg, subframes=options.subframes,
                           location_interpolation=options.location_interpolation,
                           location_tolerance=s.location_tolerance))
    frames, _, _, _ = key_poses(target)
    return measure_smoothing(recording_twin, twin.id, frames, options.subframes, s.smooth_deg)


def measure_smoothing(recording_twin, smoothed_twin, frames, subframes, smooth_deg):
    """The figures of the Smoothed twin (an object) against the recording (``recording_twin``), measured
    on what the depsgraph evaluates for both on the comparison's grid of the recorded ``frames`` (K,)
    at ``subframes`` samples a frame, and the keys its curves hold now. ``smooth_deg``: the bound it
    was baked with. Returns a dict of figures (JSON-ready)."""
    t = core.sample_grid(frames, subframes)
    whole = core.sample_grid(frames, 1)
    both = evaluate_twins({"recording": recording_twin, "smoothed": smoothed_twin}, t)
    rec, smo = both["recording"][0], both["smoothed"][0]
    dev = np.degrees(core.angle_between(rec, smo))
    at = np.searchsorted(t, whole)
    worst = int(dev.argmax())
    rotation_keys, location_keys = _key_counts(twin_target(smoothed_twin))
    return {"smooth_deg": smooth_deg, "recording_twin": recording_twin.name, "smoothed_twin": smoothed_twin.name,
            "recorded_poses": len(frames),
            "jitter_before_deg_per_frame2": rms_angular_acceleration(rec[at], whole),
            "jitter_after_deg_per_frame2": rms_angular_acceleration(smo[at], whole),
            "max_departure_deg": float(dev[worst]),
            "max_departure_frame": float(t[worst]), "rotation_keys": rotation_keys,
            "location_keys": location_keys}


def _key_counts(target):
    """Keys on ``target``'s rotation_quaternion and location channels now (the most on one channel)."""
    curves = target.curves()
    return tuple(max((len(fc.keyframe_points) for fc in target.own(curves, prop)), default=0)
                 for prop in ("rotation_quaternion", "location"))


def remeasured_smoothing(doc):
    """The smoothing figures of the comparison ``doc`` (a metrics document with ``"smoothing"``) measured
    again on its twins as they are now (:func:`measure_smoothing`: an edit to the Smoothed twin shows),
    or None when the source's SLERP or Smoothed twin is gone."""
    twins = panel_twins(doc["source"])
    if SMOOTHED not in twins or "SLERP" not in twins:
        return None
    return measure_smoothing(twins["SLERP"], twins[SMOOTHED], np.asarray(doc["key_frames"], dtype=np.float64),
                             doc["samples_per_frame"], doc["smoothing"]["smooth_deg"])


def smoothing_sentence(figures):
    """One line for the Flight tab and the reports."""
    f = figures
    return (f"Smoothed ({f['smooth_deg']:g}°) against the recording ('{f['recording_twin']}'): jitter "
            f"{f['jitter_before_deg_per_frame2']:.4f} → {f['jitter_after_deg_per_frame2']:.4f}°/frame², "
            f"largest departure {f['max_departure_deg']:.3f}° at frame {f['max_departure_frame']:g}, "
            f"{f['rotation_keys']} rotation keys for {f['recorded_poses']} recorded poses")
