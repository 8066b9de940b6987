"""What a smoothed bake (Smooth above 0) keeps, warns about or refuses, as Problem values."""

import numpy as np

from ...options import TOLERANCE
from ...problems import refusal, warning

__all__ = ["MIN_RECORDED_POSES", "smoothing_problems", "departure_problem"]

# Fewer key poses than this are no recording to smooth.
MIN_RECORDED_POSES = 3
# Mean spacing (frames) of the key poses above which they are no longer one a frame.
_RECORDING_SPACING = 2.0


def smoothing_problems(name, options, frames, write_location):
    """Problems of smoothing the key poses at ``frames`` (K,) of the object called ``name`` with
    ``options`` (:class:`addon.operation_options.BakeOptions`, ``smooth_deg > 0``);
    ``write_location``: the bake writes the location path."""
    k = len(frames)
    if k < MIN_RECORDED_POSES:
        return [refusal(f"Smooth needs a recording (a key pose on every frame): '{name}' has {k} key pose(s); "
                        "set Smooth to 0 or capture a recording", "smooth_deg")]
    out = []
    if options.timing == "CONSTANT_SPEED":
        out.append(warning("Constant Speed timing (and its ease) does not apply with Smooth: the smoothed "
                           "flight keeps the recording's own timing", "timing"))
    if np.float32(options.tolerance_deg) != np.float32(TOLERANCE.default):     # a setting is stored as float32
        out.append(warning(f"Tolerance {options.tolerance_deg:g}° does not apply with Smooth: the smoothed keys "
                           f"keep within Smooth ({options.smooth_deg:g}°) of the recording", "tolerance_deg"))
    spacing = float(np.diff(frames).mean())
    if spacing > _RECORDING_SPACING:
        out.append(warning(f"Smooth is meant for a recording: these {k} key poses are {spacing:.1f} frames apart "
                           f"on average, so between them the recording is their {options.method} curve",
                           "smooth_deg"))
    where = f", its location within {options.location_tolerance:g} of the recorded locations" if write_location else ""
    out.append(warning(f"Smooth {options.smooth_deg:g}°: the flight passes within {options.smooth_deg:g}° of each "
                       f"of the {k} recorded key poses, not through them{where}", "key poses"))
    return out


def departure_problem(options, measured_deg, frame):
    """A warning when the smoothed flight, as Blender evaluates it, departs from the recording by
    more than Smooth (``measured_deg`` at ``frame``): a bound finer than the recording's own turns
    between frames (SLERP turns a corner at every recorded pose), or None."""
    if measured_deg <= options.smooth_deg:
        return None
    corner = " (SLERP turns a corner at every recorded pose, which a smooth curve cannot follow; " \
             "SQUAD reads the recording smoothly)" if options.method == "SLERP" else ""
    return warning(f"Smooth {options.smooth_deg:g}° is finer than a smooth curve can follow this recording"
                   f"{corner}: the largest departure is {measured_deg:.3f}° at frame {frame:g}; "
                   "raise Smooth", "smooth_deg")
