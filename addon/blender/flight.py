"""The bake library: key poses in, ordinary keyframes out, the user's animation kept.

Operators are thin adapters over these functions (as Blender's ``NLA_OT_bake`` over
``bpy_extras.anim_utils``). Non-destructive: the bake goes into its own action, a
copy of the user's (so channels other than rotation and location keep animating);
the user's action is kept with a fake user and remembered, and :func:`restore`
puts it back exactly. What the rest of the transform stack needs (deltas, drivers,
NLA, constraints, linked data) is decided by :func:`.stack.plan_bake`: the bake
writes ``rotation_quaternion`` (the delta carried over as ``delta_rotation_quaternion``)
and a location path only where the user's action keys location or the key poses move.
"""

import time

import bpy
import numpy as np

from .. import core, options
from ..core.paths import LOCATION_INTERPOLATIONS, interpolate_locations, key_velocities
from ..core.sparse import location_span_errors, reduce_keys
from ..core.timing import TIMINGS, constant_speed_times
from . import fcurves, stack, twins
from .bake_rotation import bake_rotation
from .keys import flight_fingerprint, hand_edit_warning, turn_warnings
from .stack import editable_problem, rotation_constraints

__all__ = ["BakeRequest", "BakeResult", "MAX_SAMPLES", "editable_problem", "key_poses",
           "rotation_constraints", "bake", "restore", "key_poses_path", "write_key_pose_path"]

# Above this many samples a bake is refused (a million frames would need ~0.6 GB of
# keyframes and many seconds); the limit is the reason given to the user.
MAX_SAMPLES = 1_000_000


class BakeRequest:
    """What to bake; defaults as ``Object.qflight``'s."""

    def __init__(self, method="SQUAD", timing="KEYED", tolerance_deg=options.TOLERANCE.default, subframes=1,
                 location_interpolation="SMOOTH", ease_in=0.0, ease_out=0.0,
                 location_tolerance=0.001, clamp=False):
        self.method, self.timing, self.clamp = method, timing, bool(clamp)
        self.tolerance_deg, self.location_tolerance = float(tolerance_deg), float(location_tolerance)
        self.subframes = int(subframes)
        self.location_interpolation = location_interpolation
        self.ease_in, self.ease_out = float(ease_in), float(ease_out)

    @classmethod
    def from_settings(cls, s, **overrides):
        kw = dict(method=s.method, timing=s.timing, tolerance_deg=s.tolerance_deg,
                  subframes=s.subframes, location_interpolation=s.location_interpolation,
                  ease_in=s.ease_in, ease_out=s.ease_out, location_tolerance=s.location_tolerance,
                  clamp=s.clamp)
        kw.update(overrides)
        return cls(**kw)


class BakeResult:
    def __init__(self):
        self.samples = 0
        self.rotation_keys = 0
        self.location_keys = 0
        self.max_error_deg = 0.0
        self.seconds = 0.0
        self.warnings = []


def key_poses(obj):
    """Key poses of ``obj`` sorted by frame, with poses on one frame merged.

    Returns ``(frames (K,), locations (K, 3), quats (K, 4), notes)``; the later pose
    in the list wins on a shared frame, and ``notes`` says which frames were merged and
    between which poses the source animation turned more than 180°.
    Raises ``ValueError`` naming the pose for a NaN or zero rotation.
    """
    poses = obj.qflight.keys
    k = len(poses)
    if not k:
        return np.zeros(0), np.zeros((0, 3)), np.zeros((0, 4)), []
    frames, locs, quats = np.empty(k, np.float32), np.empty(3 * k, np.float32), np.empty(4 * k, np.float32)
    poses.foreach_get("frame", frames)
    poses.foreach_get("location", locs)
    poses.foreach_get("rotation", quats)
    turns = np.empty(k, np.float32)
    poses.foreach_get("turn_deg", turns)
    frames, locs, quats = frames.astype(float), locs.reshape(k, 3).astype(float), quats.reshape(k, 4).astype(float)
    nan = ~(np.isfinite(quats).all(axis=1) & np.isfinite(locs).all(axis=1) & np.isfinite(frames))
    if nan.any():
        i = int(np.argmax(nan))
        raise ValueError(f"key pose {i + 1} (frame {frames[i]:g}) has a value that is not a number")
    zero = ~quats.any(axis=1)
    if zero.any():
        i = int(np.argmax(zero))
        raise ValueError(f"key pose {i + 1} (frame {frames[i]:g}) has a zero rotation quaternion")
    order = np.argsort(frames, kind="stable")
    frames, locs, quats, turns = frames[order], locs[order], quats[order], turns[order]
    last_of_frame = np.append(frames[1:] != frames[:-1], True)
    notes = []
    merged = np.unique(frames[~last_of_frame])
    if len(merged):
        notes.append("merged key poses sharing frame " + ", ".join(f"{f:g}" for f in merged)
                     + " (the later one in the list is used)")
    keep = last_of_frame
    frames, locs, quats, turns = frames[keep], locs[keep], core.normalize(quats[keep]), turns[keep]
    notes += turn_warnings(frames, turns, quats)
    return frames, locs, quats, notes


def key_poses_path(frames, locs, mode):
    """What the location curves need on the keys' timing: (mode, frames, locs, velocities)."""
    vel = key_velocities(locs, frames) if mode == "SMOOTH" else None
    return mode, frames, locs, vel


def write_key_pose_path(obj, path):
    """Write the location path through the key poses (see :func:`key_poses_path`)."""
    mode, frames, locs, vel = path
    if mode == "SMOOTH":
        fcurves.write_bezier_channels(obj, "location", frames, locs, vel)
    else:
        fcurves.write_channels(obj, "location", frames, locs)


def _ensure_flight_action(obj, delta):
    """Assign the object's flight action (created from its current action if needed) in
    quaternion mode, with the delta rotation carried over as the quaternion ``delta``."""
    s = obj.qflight
    if not s.is_baked:
        s.original_delta_quaternion = tuple(obj.delta_rotation_quaternion)
        s.original_rotation_quaternion = tuple(obj.rotation_quaternion)
        s.original_location = tuple(obj.location)
        ad = obj.animation_data
        original = ad.action if ad else None
        s.original_action = original
        s.original_slot = fcurves.slot_identifier(obj) or ""
        s.original_rotation_mode = obj.rotation_mode
        s.original_fake_user = bool(original and original.use_fake_user)
        flight = original.copy() if original else bpy.data.actions.new(f"{obj.name} Flight")
        flight.name = f"{obj.name} Flight"
        if original is not None:
            original.use_fake_user = True          # kept in the .blend while unassigned
        s.flight_action = flight
        s.is_baked = True
        fcurves.assign_action(obj, flight, s.original_slot or None)
    elif obj.animation_data is None or obj.animation_data.action != s.flight_action:
        fcurves.assign_action(obj, s.flight_action, s.original_slot or None)
    # rotation_quaternion and location curves are rewritten in place; the user's other
    # rotation channels would only confuse whoever opens the flight action.
    fcurves.remove_fcurves(obj, ("rotation_euler", "rotation_axis_angle", "rotation_mode"))
    obj.delta_rotation_quaternion = tuple(delta)
    stack.set_rotation_mode(obj, "QUATERNION")


def bake(obj, request, progress=None):
    """Bake ``obj``'s key poses into its flight action. Returns a :class:`BakeResult`.

    Raises ``ValueError`` with the reason, before changing anything, when the object
    cannot be baked or the request is invalid.
    """
    say = progress or (lambda msg: None)
    t_start = time.perf_counter()
    problem = editable_problem(obj)
    if problem:
        raise ValueError(problem)
    if request.method not in core.METHODS:
        raise ValueError(f"unknown method {request.method!r}")
    if request.subframes < 1:
        raise ValueError(f"subframes must be at least 1, got {request.subframes}")
    if request.timing not in TIMINGS:
        raise ValueError(f"unknown timing {request.timing!r}: use one of {', '.join(TIMINGS)}")
    if request.location_interpolation not in LOCATION_INTERPOLATIONS:
        raise ValueError(f"unknown location interpolation {request.location_interpolation!r}")
    frames, locs, quats, notes = key_poses(obj)
    if len(frames) == 0:
        raise ValueError(f"'{obj.name}' has no key poses: capture them from its animation "
                         "or add them first")
    result = BakeResult()
    result.warnings += notes
    span = frames[-1] - frames[0]
    n = int(round(span * request.subframes)) + 1
    if n > MAX_SAMPLES:
        raise ValueError(f"the key range spans {span:g} frames; at {request.subframes} sample(s) per frame "
                         f"that is {n:,} samples, more than the {MAX_SAMPLES:,} a bake may write")
    if len(frames) == 1:
        result.warnings.append(f"only one key pose (frame {frames[0]:g}): the bake holds it")
    plan = stack.plan_bake(obj, locs)
    if plan.refusal:
        raise ValueError(plan.refusal)
    result.warnings += plan.warnings
    # Key poses are local transforms, deltas included: the channels get them without the
    # delta (rotation D · R, location + delta_location), so the evaluated pose is the key pose.
    quats = core.make_continuous(core.multiply(core.conjugate(plan.delta), quats))
    locs = locs - stack.delta_locations(obj, frames)

    t = core.sample_grid(frames, request.subframes)      # every key time is a sample
    n = len(t)
    say(f"sampling {n} times with {request.method}")
    curve_t = t
    if request.timing == "CONSTANT_SPEED" and len(frames) > 1:
        curve_t = constant_speed_times(quats, frames, t, request.method, request.ease_in, request.ease_out,
                                       request.clamp)
    loc_keys = p = None
    if not plan.write_location:
        pass                                 # location is the user's stack's, left alone
    elif request.timing == "KEYED" and len(frames) > 1:
        # On the keys' own timing the location path needs keys at the key poses only:
        # LINEAR keys for straight segments, Bezier keys with handles a third of the way
        # along the spline's velocity for SMOOTH (exactly its cubic), at any frame or subframe.
        loc_keys = key_poses_path(frames, locs, request.location_interpolation)
    else:
        p = interpolate_locations(locs, frames, curve_t, request.location_interpolation)
    loc_idx = np.arange(n)
    if request.tolerance_deg > 0 and n > 2 and p is not None:
        keyed = np.searchsorted(t, frames) if request.timing == "KEYED" else ()
        loc_idx = reduce_keys(n, location_span_errors(t, p), max(request.location_tolerance, 1e-6), keyed)

    n_loc = len(frames) if loc_keys is not None else (len(loc_idx) if p is not None else 0)
    edited = hand_edit_warning(obj, "this bake replaced those edits (undo brings them back)")
    if edited:
        result.warnings.append(edited)
    say("choosing and writing the rotation keys")
    _ensure_flight_action(obj, plan.delta)
    rotation, result.max_error_deg = bake_rotation(obj, quats, frames, t, request)
    if plan.write_location:                  # a fresh path: no modifier or extrapolation of the user's
        fcurves.remove_fcurves(obj, ("location",))
    if loc_keys is not None:
        write_key_pose_path(obj, loc_keys)
    elif p is not None:
        fcurves.write_channels(obj, "location", t[loc_idx], p[loc_idx])
    else:                                    # the user's action keys no location: none of ours either
        fcurves.remove_fcurves(obj, ("location",))
        obj.location = tuple(obj.qflight.original_location)
    obj.qflight.flight_fingerprint = flight_fingerprint(obj)
    rot_idx = rotation.keys.x
    result.samples, result.rotation_keys, result.location_keys = n, len(rot_idx), n_loc
    result.seconds = time.perf_counter() - t_start
    return result


def restore(obj):
    """Put back the animation, rotation mode, static rotation values, quaternion delta and
    fake-user state the first bake replaced; the object's comparison twins are removed."""
    s = obj.qflight
    if not s.is_baked:
        raise ValueError(f"'{obj.name}' has no bake to restore")
    problem = editable_problem(obj)
    if problem:
        raise ValueError(problem)
    original, flight = s.original_action, s.flight_action
    fcurves.assign_action(obj, original, s.original_slot or None)
    if original is None and obj.animation_data is not None:
        obj.animation_data.action = None
    if original is not None:
        original.use_fake_user = s.original_fake_user
    stack.set_rotation_mode(obj, s.original_rotation_mode or obj.rotation_mode)
    obj.delta_rotation_quaternion = tuple(s.original_delta_quaternion)
    obj.rotation_quaternion = tuple(s.original_rotation_quaternion)
    obj.location = tuple(s.original_location)
    s.is_baked = False
    s.flight_fingerprint = ""
    s.flight_action = None
    s.original_action = None
    if flight is not None and flight.users == 0:
        bpy.data.actions.remove(flight)
    twins.remove_comparison(obj.name)
