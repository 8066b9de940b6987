"""What animates an object besides its action: the transform stack a bake must keep.

Blender builds an object's local matrix as ``T(location + delta_location) ·
R(D · R) · S(scale · delta_scale)`` where ``D`` is the delta rotation in the
object's rotation mode (``delta_rotation_euler`` in its Euler order, or
``delta_rotation_quaternion``); the active action is evaluated on top of the NLA
tracks beneath it, drivers override the F-curve of their channel, and constraints
act on the result. This module reads that stack and says what a bake or a
comparison twin can keep, must warn about, or must refuse
(../shared/blender-api-notes.md section 12).
"""

from contextlib import contextmanager

import bpy
import numpy as np

from .. import core
from . import fcurves, stack_extra, world

__all__ = ["ROTATION_PATHS", "editable_problem", "user_curves", "animated", "delta_locations", "rotation_constraints", "drivers", "nla_channels",
           "nla_key_times",
           "delta_quaternion", "user_rotation_mode", "Plan", "plan_bake", "evaluated_basis",
           "evaluating_original"]

ROTATION_PATHS = fcurves.ROTATION_PATHS
DELTA_ROTATION_PATHS = ("delta_rotation_euler", "delta_rotation_quaternion")
# Constraints that decide or change the rotation after the F-curves.
ROTATION_CONSTRAINTS = {"TRACK_TO", "DAMPED_TRACK", "LOCKED_TRACK", "COPY_ROTATION",
                        "COPY_TRANSFORMS", "CHILD_OF", "LIMIT_ROTATION", "TRANSFORM",
                        "FOLLOW_PATH", "ACTION", "PIVOT", "ARMATURE", "TRANSFORM_CACHE"}


def _linked(idb):
    return idb is not None and (idb.library is not None or idb.override_library is not None)


def editable_problem(obj):
    """Why ``obj`` (or an action it uses) must not be written to (a sentence), or None."""
    if _linked(obj):
        kind = "linked from a library" if obj.library else "a library override"
        return f"'{obj.name}' is {kind} and cannot be edited: make it local first"
    ad = obj.animation_data
    if ad is None:
        return None
    if ad.use_tweak_mode:
        return f"'{obj.name}' is in NLA tweak mode: leave tweak mode first"
    s = obj.qflight
    for action in (ad.action, s.original_action if s.is_baked else None):
        if _linked(action):
            kind = "linked from a library" if action.library else "a library override"
            return f"the action '{action.name}' of '{obj.name}' is {kind}: make it local first"
    return None


def rotation_constraints(obj):
    """Names of enabled constraints that override or change the rotation."""
    return [c.name for c in obj.constraints if c.type in ROTATION_CONSTRAINTS and not c.mute
            and c.influence > 0]


def drivers(obj):
    """Channels driven on ``obj``: list of ``(data_path, index)`` of enabled drivers."""
    ad = obj.animation_data
    if ad is None:
        return []
    return [(d.data_path, d.array_index) for d in ad.drivers if not d.mute]


def nla_channels(obj):
    """Channels the NLA tracks beneath the action animate: dict ``(path, index) -> track name``."""
    ad = obj.animation_data
    if ad is None or not ad.use_nla:
        return {}
    out = {}
    for track in ad.nla_tracks:
        if track.mute:
            continue
        for strip in track.strips:
            if strip.mute or strip.action is None:
                continue
            slot = getattr(strip, "action_slot", None)
            for fc in fcurves.action_fcurves(strip.action, slot.identifier if slot else None):
                out.setdefault((fc.data_path, fc.array_index), track.name)
    return out


def nla_key_times(obj, paths):
    """Scene times of the keys on ``paths`` in the NLA strips beneath (strip offset, scale,
    repeats and reversal applied): sorted list of floats."""
    ad = obj.animation_data
    if ad is None or not ad.use_nla:
        return []
    out = set()
    for track in (t for t in ad.nla_tracks if not t.mute):
        for strip in (s for s in track.strips if not s.mute and s.action is not None):
            slot = getattr(strip, "action_slot", None)
            a0, a1 = strip.action_frame_start, strip.action_frame_end
            period = (a1 - a0) * strip.scale
            for fc in fcurves.action_fcurves(strip.action, slot.identifier if slot else None):
                if fc.data_path not in paths:
                    continue
                for kp in fc.keyframe_points:
                    k = float(kp.co[0])
                    if not a0 - 1e-6 <= k <= a1 + 1e-6:
                        continue
                    into = (a1 - k) if strip.use_reverse else (k - a0)     # a reversed strip plays backwards
                    for r in range(max(1, int(np.ceil(strip.repeat - 1e-9)))):
                        t = strip.frame_start + r * period + into * strip.scale
                        if t <= strip.frame_end + 1e-6:
                            out.add(float(np.float32(t)))
    return sorted(out)


def user_rotation_mode(obj):
    """The rotation mode of the user's own animation (the one before a bake)."""
    s = obj.qflight
    return (s.original_rotation_mode or obj.rotation_mode) if s.is_baked else obj.rotation_mode


def delta_quaternion(obj, mode=None):
    """The delta rotation ``D`` (4,) that rotation ``mode`` (default: the object's) applies."""
    mode = mode or obj.rotation_mode
    if mode == "QUATERNION":
        return core.normalize(np.array(obj.delta_rotation_quaternion, dtype=np.float64))
    if mode == "AXIS_ANGLE":                 # Blender keeps no editable axis-angle delta
        return np.array([1.0, 0.0, 0.0, 0.0])
    return core.from_euler(np.array(obj.delta_rotation_euler, dtype=np.float64), mode)


def _names(channels):
    return ", ".join(f"{p}[{i}]" for p, i in channels)


class Plan:
    """What a bake of ``obj`` does to its stack: refusal, warnings, which channels it writes.

    ``refusal`` is a sentence or None; ``warnings`` a list of sentences; ``write_location``
    whether the bake writes the location path; ``delta`` the quaternion delta (4,) the
    baked object carries (the user's delta, in quaternion form).
    """

    def __init__(self):
        self.refusal = None
        self.warnings = []
        self.write_location = True
        self.delta = np.array([1.0, 0.0, 0.0, 0.0])


def user_curves(obj):
    """The F-curves of the user's own action (the remembered original while baked)."""
    s = obj.qflight
    if s.is_baked:
        return list(fcurves.action_fcurves(s.original_action, s.original_slot or None))
    return list(fcurves.object_fcurves(obj))


def _user_channels(obj):
    """Channels the user's own action keys: set of ``(path, index)``."""
    return {(fc.data_path, fc.array_index) for fc in user_curves(obj) if not fc.mute}


def plan_bake(obj, key_locations=None):
    """Read ``obj``'s stack and decide how a bake keeps it (a :class:`Plan`).

    Refused: linked data, a driver on a channel the bake writes or on a driven Euler
    delta, an action that blends (not Replace at full influence) over NLA channels the
    bake writes. Warned: drivers and NLA rotation the bake replaces, constraints that
    override the rotation. The location path is written when the user's action keys
    location, or when nothing else animates it and ``key_locations`` (K, 3) move.
    """
    plan = Plan()
    plan.refusal = editable_problem(obj)
    if plan.refusal:
        return plan
    mode = user_rotation_mode(obj)
    plan.delta = (core.normalize(np.array(obj.delta_rotation_quaternion, dtype=np.float64))
                  if obj.qflight.is_baked else delta_quaternion(obj, mode))
    driven, nla, own = drivers(obj), nla_channels(obj), _user_channels(obj)
    readers, plan.warnings = stack_extra.readers_said(obj, mode)
    plan.refusal = (stack_extra.time_problem() or stack_extra.solo_problem(obj) or stack_extra.borrowed_order_problem(obj, mode)
                    or stack_extra.animated_delta_problem(obj, user_curves(obj), nla, mode=mode) or readers)
    if plan.refusal:
        return plan
    location_sources = [c for c in driven if c[0] == "location"] + [c for c in nla if c[0] == "location"]
    if any(c[0] == "location" for c in own):
        plan.write_location = True
    elif location_sources:
        plan.write_location = False
    else:
        s = obj.qflight
        static = np.array(s.original_location if s.is_baked else obj.location) + np.array(obj.delta_location)
        plan.write_location = key_locations is not None and len(key_locations) > 0 and \
            not np.allclose(key_locations, static, atol=1e-6)
    written = ("rotation_quaternion", "delta_rotation_quaternion", "rotation_mode")
    bad = [c for c in driven if c[0] in written]
    if mode not in ("QUATERNION", "AXIS_ANGLE"):
        bad += [c for c in driven if c[0] == "delta_rotation_euler"]
    if bad:
        plan.refusal = (f"a driver on {_names(bad)} of '{obj.name}' would override what the bake writes "
                        "and move the key poses: remove or mute the driver first")
        return plan
    ad = obj.animation_data
    beneath = [c for c in nla if c[0] in ROTATION_PATHS or (plan.write_location and c[0] == "location")]
    if beneath and (ad.action_blend_type != "REPLACE" or ad.action_influence < 1.0):
        plan.refusal = (f"the action of '{obj.name}' blends ({ad.action_blend_type.title()}, influence "
                        f"{ad.action_influence:g}) with {_names(beneath)} from NLA track '{nla[beneath[0]]}': "
                        "a baked rotation would be blended too and miss the key poses; set the action's "
                        "blending to Replace at influence 1 first")
        return plan
    replaced = [c for c in driven if c[0] in ROTATION_PATHS]
    if replaced:
        plan.warnings.append(f"the driver on {_names(replaced)} no longer applies after the bake "
                             "(quaternion mode): its motion between key poses is replaced by the baked rotation")
    nla_rot = [c for c in nla if c[0] in ROTATION_PATHS]
    if nla_rot:
        plan.warnings.append(f"NLA track '{nla[nla_rot[0]]}' animates {_names(nla_rot)}: the baked rotation "
                             "replaces its motion between key poses (the key poses keep it)")
    if plan.write_location:
        over = [c for c in nla if c[0] == "location" and c not in own]
        if over:
            plan.warnings.append(f"the baked location path overrides {_names(over)} from NLA track "
                                 f"'{nla[over[0]]}'")
        loc_driven = [c for c in driven if c[0] == "location"]
        if loc_driven:
            plan.warnings.append(f"the driver on {_names(loc_driven)} overrides the baked location path "
                                 "(it keeps animating that channel)")
    constrained = rotation_constraints(obj)
    if constrained:
        plan.warnings.append("constraints override the baked rotation: " + ", ".join(constrained))
    plan.warnings += stack_extra.curve_warnings(obj, user_curves(obj), plan.write_location)
    return plan


def animated(obj, paths):
    """Whether the user's action, the NLA or a driver animates any of ``paths`` on ``obj``."""
    return any(p in paths for p, _ in list(_user_channels(obj)) + list(nla_channels(obj)) + drivers(obj))


def delta_locations(obj, frames):
    """The delta location (K, 3) the user's stack gives at each key time ``frames``."""
    with evaluating_original(obj):
        return stack_extra.key_delta_locations(obj, frames, animated(obj, ("delta_location",)))


def evaluated_basis(obj, times):
    """Local matrices (n, 4, 4) Blender evaluates for ``obj`` at ``times`` (frames).

    Everything that animates the object's own transform counts: active action, NLA,
    drivers, deltas, static channels. The scene's frame is restored afterwards.
    """
    return world.evaluated_matrices(obj, times, "matrix_basis")


def _rotation_values(obj):
    return (tuple(obj.rotation_euler), tuple(obj.rotation_quaternion), tuple(obj.rotation_axis_angle))


def _set_rotation_values(obj, values):
    obj.rotation_euler, obj.rotation_quaternion, obj.rotation_axis_angle = values


def set_rotation_mode(obj, mode):
    """Switch ``obj.rotation_mode`` without converting (and so losing) its static rotation values."""
    if obj.rotation_mode != mode:
        values = _rotation_values(obj)
        obj.rotation_mode = mode
        _set_rotation_values(obj, values)


@contextmanager
def evaluating_original(obj):
    """While in the block, a baked ``obj`` evaluates its user's original animation."""
    s = obj.qflight
    if not s.is_baked:
        yield
        return
    ad = obj.animation_data
    baked = ad.action if ad else None, fcurves.slot_identifier(obj), obj.rotation_mode, \
        tuple(obj.delta_rotation_quaternion)
    try:
        fcurves.assign_action(obj, s.original_action, s.original_slot or None)
        if s.original_action is None and obj.animation_data is not None:
            obj.animation_data.action = None
        set_rotation_mode(obj, s.original_rotation_mode or obj.rotation_mode)
        obj.delta_rotation_quaternion = tuple(s.original_delta_quaternion)
        yield
    finally:
        fcurves.assign_action(obj, baked[0], baked[1])
        set_rotation_mode(obj, baked[2])
        obj.delta_rotation_quaternion = baked[3]
        scene = bpy.context.scene
        scene.frame_set(scene.frame_current, subframe=scene.frame_subframe)   # the bake's values again
