"""The smoothed bake (Smooth above 0): a recording's key poses in, a few smooth keys out.

The key poses are the recording (Capture makes one per keyed frame); between its frames
it is read with the bake's method (SLERP or SQUAD, Clamp Overshoot) and its location
with the location interpolation. :mod:`addon.core.smoothing` fits the smooth curve
within Smooth degrees of it at every check time (:func:`.rotation_keys.check_per_frame`
a frame), its knots are written as Bezier keys (ALIGNED handles a third of the interval
along the slopes: exactly the fitted spline), and the figures are measured afterwards on
Blender's own evaluation of the written curves: the largest departure from the recording,
and the jitter (RMS angular acceleration) of the recording and of the smoothed flight.
"""

import numpy as np

from ... import core
from ...core.hermite import bezier_keys
from ...core.paths import interpolate_locations
from ...core.smoothing import rms_angular_acceleration, smooth_locations, smooth_rotations
from ..animation.actions import remove_fcurves
from ..animation.keyframes import write_bezier_keys
from .rotation_keys import check_per_frame, held_values

__all__ = ["Smoothing", "bake_smoothed"]

# Margin kept below the bound by the fit (float32 keys and Blender's own evaluation).
_MARGIN = 0.98


class Smoothing:
    """Figures of a smoothed bake, measured on Blender's evaluation of the written curves:
    ``max_departure_deg`` (at ``departure_frame``), ``jitter_before`` / ``jitter_after``
    (RMS angular acceleration, °/frame², at the recording's frames), ``rotation_keys``,
    ``location_keys``, ``max_location_departure`` (scene units, or None) and ``frames``,
    the recording's length in poses."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def sentence(self, bound_deg):
        loc = "" if self.max_location_departure is None else \
            f", location within {self.max_location_departure:.4g}"
        return (f"Smooth {bound_deg:g}°: jitter (RMS angular acceleration) {self.jitter_before:.4f} → "
                f"{self.jitter_after:.4f}°/frame², largest departure from the recording "
                f"{self.max_departure_deg:.3f}° at frame {self.departure_frame:g}{loc}, "
                f"{self.rotation_keys} rotation keys for {self.frames} recorded poses")


def _write_spline(target, path, spline):
    keys = bezier_keys(spline.knots, spline.values, spline.slopes, spline.slopes)
    write_bezier_keys(target.id, target.path(path), keys, np.ones(len(spline.knots), bool))
    return len(spline.knots)


def bake_smoothed(target, start, options):
    """Write the smoothed flight of the recording ``start`` (:class:`.bake.BakeStart`: its frames
    (K,), channel locations (K, 3) and the flight through its channel rotations, read between the
    recorded frames on its own timing) into ``target``'s flight action, which must be assigned.
    Returns ``(Smoothing, samples, check times)``."""
    frames, locs, plan = start.frames, start.locations, start.plan
    per = check_per_frame(options.subframes)
    t = core.sample_grid(frames, 1)                 # the recording's frames (and any key times between)
    tc = core.sample_grid(frames, per)
    q, qc = start.flight.curve(t), start.flight.curve(tc)
    rotation = smooth_rotations(t, q, tc, qc, _MARGIN * options.smooth_deg - 1e-5)
    n_rot = _write_spline(target, "rotation_quaternion", rotation.spline)
    held = core.normalize(held_values(target, "rotation_quaternion", 4, tc))
    dev = np.degrees(core.angle_between(held, qc))
    at_t = np.searchsorted(tc, t)
    loc_keys, loc_dev = 0, None
    location = target.path("location")
    if plan.write_location:
        remove_fcurves(target.id, (location,))       # a fresh path: no modifier or extrapolation of the user's
        p = interpolate_locations(locs, frames, t, options.location_interpolation)
        pc = interpolate_locations(locs, frames, tc, options.location_interpolation)
        path = smooth_locations(t, p, tc, pc, _MARGIN * max(options.location_tolerance, 1e-6))
        loc_keys = _write_spline(target, "location", path.spline)
        loc_dev = float(np.linalg.norm(held_values(target, "location", 3, tc) - pc, axis=1).max())
    else:                                            # the user's action keys no location: none of ours either
        remove_fcurves(target.id, (location,))
        target.owner.location = tuple(target.settings.original_location)
    worst = int(np.argmax(dev))
    figures = Smoothing(max_departure_deg=float(dev[worst]), departure_frame=float(tc[worst]),
                        jitter_before=rms_angular_acceleration(q, t),
                        jitter_after=rms_angular_acceleration(held[at_t], t),
                        rotation_keys=n_rot, location_keys=loc_keys, max_location_departure=loc_dev,
                        frames=len(frames))
    return figures, len(t), tc
