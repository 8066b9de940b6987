"""Compare a smoothed flight with the recording itself (the target's Smooth above 0).

With a recording (a key pose on every frame), the SLERP twin *is* the recording: it passes
through every recorded pose, SLERP between them. :func:`compare_smoothing` adds one more
twin, "Smoothed", baked with the target's Smooth, and measures both on what the
depsgraph evaluates: the jitter (RMS angular acceleration at the recorded frames) before
and after, the largest departure of the smoothed flight from the recording (on the
comparison's sample grid) and the smoothed flight's key count.
"""

import bpy
import numpy as np

from ... import core
from ...core.smoothing import rms_angular_acceleration
from ...operation_options import BakeOptions
from ..animation.twin_marks import COLLECTION, twins_in, twin_kind
from ..bake.bake import bake
from ..poses.key_list import key_poses
from .measure import evaluate_twins
from .twins import copy_object

__all__ = ["SMOOTHED", "compare_smoothing", "smoothing_sentence"]

SMOOTHED = "SMOOTHED"          # the twin's kind (not one of the four panels: it has no clip panel)


def compare_smoothing(target, recording_twin, options):
    """Build the Smoothed twin of ``target`` beside ``recording_twin`` (its SLERP twin, an object)
    and measure both. ``options``: the comparison's
    (:class:`addon.operation_options.CompareOptions`). Returns a dict of figures (JSON-ready)."""
    s = target.settings
    for old in [o for o in twins_in(target.name) if twin_kind(o) == SMOOTHED]:
        bpy.data.objects.remove(old)
    twin = copy_object(target, SMOOTHED, "Smoothed", bpy.data.collections[COLLECTION])
    result = bake(twin, BakeOptions(method="SLERP", smooth_deg=s.smooth_deg, subframes=options.subframes,
                                    location_interpolation=options.location_interpolation,
                                    location_tolerance=s.location_tolerance))
    frames, _, _, _ = key_poses(target)
    t = core.sample_grid(frames, options.subframes)
    whole = core.sample_grid(frames, 1)
    both = evaluate_twins({"recording": recording_twin, "smoothed": twin.id}, t)
    rec, smo = both["recording"][0], both["smoothed"][0]
    dev = np.degrees(core.angle_between(rec, smo))
    at = np.searchsorted(t, whole)
    worst = int(dev.argmax())
    return {"smooth_deg": s.smooth_deg, "recording_twin": recording_twin.name, "smoothed_twin": twin.name,
            "recorded_poses": len(frames),
            "jitter_before_deg_per_frame2": rms_angular_acceleration(rec[at], whole),
            "jitter_after_deg_per_frame2": rms_angular_acceleration(smo[at], whole),
            "max_departure_deg": float(dev[worst]),
            "max_departure_frame": float(t[worst]), "rotation_keys": result.rotation_keys,
            "location_keys": result.location_keys}


def smoothing_sentence(figures):
    """One line for the Flight tab and the reports."""
    f = figures
    return (f"Smoothed ({f['smooth_deg']:g}°) against the recording ('{f['recording_twin']}'): jitter "
            f"{f['jitter_before_deg_per_frame2']:.4f} → {f['jitter_after_deg_per_frame2']:.4f}°/frame², "
            f"largest departure {f['max_departure_deg']:.3f}° at frame {f['max_departure_frame']:g}, "
            f"{f['rotation_keys']} rotation keys for {f['recorded_poses']} recorded poses")
