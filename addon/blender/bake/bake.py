"""The bake library: a target's key poses in, ordinary keyframes out (``qflight.bake``'s library).

The operator is a thin adapter over :func:`bake` (as Blender's ``NLA_OT_bake`` over
``bpy_extras.anim_utils``). What the rest of the transform stack needs (deltas, drivers,
NLA, constraints, linked data) is decided by :func:`..stack.planner.plan_bake`: the bake
writes ``rotation_quaternion`` (the delta carried over as ``delta_rotation_quaternion``)
and a location path only where the user's action keys location or the key poses move.
"""

import time

import numpy as np

from ... import core
from ...operation_options import MAX_SAMPLES
from ...core.paths import interpolate_locations
from ...core.sparse import location_span_errors, reduce_keys
from ...problems import Problem, Refused, raise_refusals, refusal, sentences, warning
from ..animation.keyframes import write_channels
from ..animation.actions import remove_fcurves
from ..poses.fingerprint import flight_fingerprint, hand_edit_warning
from ..poses.key_list import key_poses_with_turns
from ..stack import checks, planner, sources
from .flight_action import ensure_flight_action
from .location_path import key_poses_path, write_key_pose_path
from .rotation_keys import bake_rotation
from .smoothed import bake_smoothed

__all__ = ["BakeResult", "BakeStart", "DENSE_BOUND_DEG", "dense_off", "above_tolerance", "prepare", "bake", "STEPS"]

STEPS = 2                  # the messages a bake gives its ``progress`` callback


class BakeResult:
    """What a bake wrote: sample and key counts, the measured error, the time and its ``problems``
    (warnings, :class:`~addon.problems.Problem` values naming what they are about)."""

    def __init__(self):
        self.samples = 0
        self.rotation_keys = 0
        self.location_keys = 0
        self.max_error_deg = 0.0
        self.seconds = 0.0
        self.problems = []
        self.smoothing = None                # Smooth above 0: the figures (smoothed.Smoothing)
        self.unmeasured = None               # (target, RotationKeys) while the error is left to measure

    @property
    def warnings(self):
        """The warnings' sentences, in the order they were found."""
        return sentences(self.problems)

    def warn(self, *found):
        """Add the warnings ``found`` (Problems or sentences; None is skipped)."""
        self.problems += [w if isinstance(w, Problem) else warning(w) for w in found if w]


def _location(target, plan, frames, locs, t, curve_t, options):
    """``(key pose path or None, sampled path (n, 3) or None, sample indices to key)``."""
    loc_keys = p = None
    if not plan.write_location:
        pass                                 # location is the user's stack's, left alone
    elif options.timing == "KEYED" and len(frames) > 1:
        # On the keys' own timing the location path needs keys at the key poses only:
        # LINEAR keys for straight segments, Bezier keys with handles a third of the way
        # along the spline's velocity for SMOOTH (exactly its cubic), at any frame or subframe.
        loc_keys = key_poses_path(frames, locs, options.location_interpolation)
    else:
        p = interpolate_locations(locs, frames, curve_t, options.location_interpolation)
    loc_idx = np.arange(len(t))
    if options.tolerance_deg > 0 and len(t) > 2 and p is not None:
        keyed = np.searchsorted(t, frames) if options.timing == "KEYED" else ()
        loc_idx = reduce_keys(len(t), location_span_errors(t, p), max(options.location_tolerance, 1e-6), keyed)
    return loc_keys, p, loc_idx


# Tolerance 0 keys every sample and promises Blender's evaluation within this of the exact curve.
DENSE_BOUND_DEG = 0.01


def dense_off(error_deg, options, frames):
    """The warning for keys at every sample that Blender plays farther off the exact curve than
    :data:`DENSE_BOUND_DEG` (a sentence), or None: far from frame 0 float32 frames are the reason,
    else a curve turning too sharply between samples."""
    if options.tolerance_deg > 0 or error_deg is None or error_deg <= DENSE_BOUND_DEG:
        return None
    coarse = _coarse_frames(frames, "keys nearer frame 0 keep it")
    why = coarse or (": it turns too sharply between samples for keys at every sample to follow; more "
                     f"Subframes (now {options.subframes}) keep it closer")
    return f"Blender plays the keys up to {error_deg:.4f}° off the exact curve{why}"


def _coarse_frames(frames, fix="keys nearer frame 0 or a larger tolerance keep it"):
    """Why Blender plays keys off far from frame 0 (float32 frames) and ``fix``, or '' near it."""
    far = float(np.abs(frames).max())
    step = float(np.spacing(np.float32(far)))
    return f": at frame {far:g} Blender keeps times to 1/{round(1 / step)} of a frame; {fix}" if step >= 2.0 ** -12 else ""


def above_tolerance(error_deg, tolerance_deg, frames, subframes=None):
    """The warning for sparse keys Blender plays farther off than the tolerance (a sentence).
    ``subframes``: given where every sample is keyed already (a key pose at every one), so only more
    samples a frame bring the keys closer (unless far from frame 0, where float32 frames are the reason)."""
    said = f"Blender plays the keys up to {error_deg:.4f}° off, above the {tolerance_deg:g}° tolerance"
    coarse = _coarse_frames(frames)
    if coarse or subframes is None:
        return said + coarse
    return (said + f": there is a key at every sample already, and it turns too sharply between them; more "
            f"Subframes (now {subframes}) keep it closer")


class BakeStart:
    """What a bake of a target starts from (:func:`prepare`), read and checked before anything is
    written: the key poses' ``frames`` (K,) and channel ``locations`` (K, 3) (deltas taken out),
    the ``flight`` through their channel rotations (:class:`addon.core.flight.Flight`, built once
    with the bake's method, clamp, timing and easing), Capture's ``notes`` and the stack's ``plan``."""

    def __init__(self, frames, locations, flight, notes, plan):
        self.frames, self.locations, self.flight, self.notes, self.plan = frames, locations, flight, notes, plan


def prepare(target, options):
    """What a bake of ``target`` with ``options`` starts from: a :class:`BakeStart`
    (:func:`..poses.key_list.key_poses_with_turns`, :func:`..stack.planner.plan_bake` and, with
    Smooth above 0, :func:`..stack.planner.plan_smoothing`). Changes nothing.

    Raises ``ValueError`` for a target that cannot be edited, has no key poses or spans more
    samples than a bake may write; the plan's refusals are in ``plan.problems``.
    """
    raise_refusals([checks.editable_problem(target)])          # before reading anything else
    frames, locs, quats, turns, notes = key_poses_with_turns(target)
    if len(frames) == 0:
        raise Refused([refusal(f"'{target.name}' has no key poses: capture them from its animation "
                               "or add them first", target.name)])
    span = frames[-1] - frames[0]
    n = int(round(span * options.subframes)) + 1
    if n > MAX_SAMPLES:
        raise Refused([refusal(f"the key range spans {span:g} frames; at {options.subframes} sample(s) per frame "
                               f"that is {n:,} samples, more than the {MAX_SAMPLES:,} a bake may write",
                               f"frames {frames[0]:g}-{frames[-1]:g}", "subframes")])
    plan = planner.plan_bake(target, locs)
    if options.smooth_deg > 0:
        planner.plan_smoothing(target, plan, options, frames)
    # Key poses are local transforms, deltas included: the channels get them without the
    # delta (rotation D · R, location + delta_location), so the evaluated pose is the key pose.
    # (Each turn is in its key pose's own axes, which the delta leaves as they are.)
    quats = core.multiply(core.conjugate(plan.delta), quats)
    flight = core.Flight(quats, frames, options.method, options.clamp, turns, options.timing,
                         options.ease_in, options.ease_out)
    return BakeStart(frames, locs - sources.delta_locations(target, frames), flight, notes, plan)


def bake(target, options, progress=None, measure=True, prepared=None):
    """Bake ``target``'s key poses into its flight action with ``options``
    (:class:`addon.operation_options.BakeOptions`). Returns a :class:`BakeResult`.

    With ``measure`` False a dense bake leaves its error to measure: ``max_error_deg`` is None
    and ``unmeasured`` says what to measure (:func:`.batch.bake_all` measures bones together).
    ``prepared``: the :class:`BakeStart` :func:`prepare` gave for ``target`` and ``options``, if
    it was called already.

    Raises ``ValueError`` (``Refused`` for the stack's refusals) with the reason, before
    changing anything, when the target cannot be baked.
    """
    say = progress or (lambda msg: None)
    t_start = time.perf_counter()
    start = prepared or prepare(target, options)
    frames, locs, flight, plan = start.frames, start.locations, start.flight, start.plan
    result = BakeResult()
    result.warn(*start.notes)
    if len(frames) == 1:
        result.warn(warning(f"only one key pose (frame {frames[0]:g}): the bake holds it", f"frame {frames[0]:g}"))
    result.warn(*raise_refusals(plan.problems))
    if options.smooth_deg > 0:
        return _bake_smoothed(target, start, options, result, say, t_start)

    t = core.sample_grid(frames, options.subframes)      # every key time is a sample
    n = len(t)
    say(f"sampling {n} times with {options.method}")
    curve_t = flight.curve_times(t)
    loc_keys, p, loc_idx = _location(target, plan, frames, locs, t, curve_t, options)
    n_loc = len(frames) if loc_keys is not None else (len(loc_idx) if p is not None else 0)
    result.warn(hand_edit_warning(target, "this bake replaced those edits (undo brings them back)"))
    say("choosing and writing the rotation keys")
    ensure_flight_action(target, plan.delta)
    rotation, result.max_error_deg = bake_rotation(target, flight, t, options, measure)
    result.warn(*planner.turn_detours(flight, rotation.tc, rotation.qc))
    if result.max_error_deg is None:
        result.unmeasured = (target, rotation)
    elif 0 < options.tolerance_deg < result.max_error_deg:
        result.warn(above_tolerance(result.max_error_deg, options.tolerance_deg, frames,
                                    options.subframes if rotation.every_sample else None))
    else:
        result.warn(dense_off(result.max_error_deg, options, frames))
    location = target.path("location")
    if plan.write_location:                  # a fresh path: no modifier or extrapolation of the user's
        remove_fcurves(target.id, (location,))
    if loc_keys is not None:
        write_key_pose_path(target, loc_keys)
    elif p is not None:
        write_channels(target.id, location, t[loc_idx], p[loc_idx], target.group)
    else:                                    # the user's action keys no location: none of ours either
        remove_fcurves(target.id, (location,))
        target.owner.location = tuple(target.settings.original_location)
    target.settings.flight_fingerprint = flight_fingerprint(target)
    result.samples, result.rotation_keys, result.location_keys = n, len(rotation.keys.x), n_loc
    result.seconds = time.perf_counter() - t_start
    return result


def _bake_smoothed(target, start, options, result, say, t_start):
    """The rest of :func:`bake` with Smooth above 0 (:mod:`.smoothed`)."""
    result.warn(hand_edit_warning(target, "this bake replaced those edits (undo brings them back)"))
    say(f"smoothing {len(start.frames)} recorded poses within {options.smooth_deg:g}°")
    ensure_flight_action(target, start.plan.delta)
    figures, result.samples, _ = bake_smoothed(target, start, options)
    result.warn(*planner.smoothing_departure(options, figures.max_departure_deg, figures.departure_frame))
    target.settings.flight_fingerprint = flight_fingerprint(target)
    result.rotation_keys, result.location_keys = figures.rotation_keys, figures.location_keys
    result.max_error_deg, result.smoothing = figures.max_departure_deg, figures
    result.seconds = time.perf_counter() - t_start
    return result
