"""What animates a target besides its own action: drivers, NLA strips beneath, constraints,
deltas, and its evaluated local transform.

Blender builds an object's local matrix as ``T(location + delta_location) ·
R(D · R) · S(scale · delta_scale)`` where ``D`` is the delta rotation in the
object's rotation mode (``delta_rotation_euler`` in its Euler order, or
``delta_rotation_quaternion``); the active action is evaluated on top of the NLA
tracks beneath it, drivers override the F-curve of their channel, and constraints
act on the result (Blender's object evaluation order: NLA, action, drivers, constraints).
"""

import numpy as np

from ..animation import depsgraph
from ..animation.actions import action_fcurves
from .bone_stack import bone_rotation_constraints
from .checks import refuse_unevaluated
from .original import evaluating_original, user_curves

__all__ = ["ROTATION_PATHS", "DELTA_ROTATION_PATHS", "ROTATION_CONSTRAINTS", "OVERRIDING_CONSTRAINTS", "rotation_constraints",
           "overriding_constraints", "drivers",
           "nla_channels", "nla_key_times", "user_channels", "animated", "delta_locations", "key_delta_locations",
           "signed_columns", "evaluated_basis"]

ROTATION_PATHS = ("rotation_quaternion", "rotation_euler", "rotation_axis_angle")
DELTA_ROTATION_PATHS = ("delta_rotation_euler", "delta_rotation_quaternion")
# Constraints that decide or change the rotation after the F-curves.
ROTATION_CONSTRAINTS = {"TRACK_TO", "DAMPED_TRACK", "LOCKED_TRACK", "COPY_ROTATION",
                        "COPY_TRANSFORMS", "CHILD_OF", "LIMIT_ROTATION", "TRANSFORM",
                        "FOLLOW_PATH", "ACTION", "PIVOT", "ARMATURE", "TRANSFORM_CACHE"}


def rotation_constraints(target):
    """Names of enabled constraints that override or change the rotation (a bone's IK chains too)."""
    if target.kind == "BONE":
        return bone_rotation_constraints(target, ROTATION_CONSTRAINTS)
    return [c.name for c in target.owner.constraints if c.type in ROTATION_CONSTRAINTS and not c.mute
            and c.influence > 0]


# Constraints that, at full influence, set the whole rotation outright (whatever the curves say);
# Copy Rotation only when it copies every axis, uninverted, replacing.
OVERRIDING_CONSTRAINTS = {"TRACK_TO", "COPY_TRANSFORMS", "COPY_ROTATION"}


def _overrides(c):
    if c.type == "COPY_ROTATION":
        return (c.use_x and c.use_y and c.use_z and not (c.invert_x or c.invert_y or c.invert_z)
                and getattr(c, "mix_mode", "REPLACE") == "REPLACE")
    return True


def overriding_constraints(target):
    """Names of enabled constraints at full influence that decide the whole rotation outright."""
    return [c.name for c in target.owner.constraints if c.type in OVERRIDING_CONSTRAINTS and not c.mute
            and c.influence >= 1.0 and c.target is not None and _overrides(c)]


def drivers(target):
    """Channels driven on ``target``: list of ``(prop, index)`` of enabled drivers."""
    ad = target.animation_data
    if ad is None:
        return []
    return [(target.prop_of(d), d.array_index) for d in ad.drivers if not d.mute and target.prop_of(d)]


def _strips(target):
    ad = target.animation_data
    if ad is None or not ad.use_nla:
        return []
    return [(track, strip) for track in ad.nla_tracks if not track.mute
            for strip in track.strips if not strip.mute and strip.action is not None]


def _strip_curves(target, strip):
    slot = getattr(strip, "action_slot", None)
    return target.own(action_fcurves(strip.action, slot.identifier if slot else None))


def nla_channels(target):
    """Channels the NLA tracks beneath the action animate: dict ``(prop, index) -> track name``."""
    out = {}
    for track, strip in _strips(target):
        for fc in _strip_curves(target, strip):
            out.setdefault((target.prop_of(fc), fc.array_index), track.name)
    return out


def nla_key_times(target, props):
    """Scene times of the keys on ``props`` in the NLA strips beneath (strip offset, scale,
    repeats and reversal applied): sorted list of floats."""
    out = set()
    for _, strip in _strips(target):
        a0, a1 = strip.action_frame_start, strip.action_frame_end
        period = (a1 - a0) * strip.scale
        for fc in _strip_curves(target, strip):
            if target.prop_of(fc) not in props:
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


def user_channels(target):
    """Channels the user's own action keys: set of ``(prop, index)``."""
    return target.channels(user_curves(target))


def animated(target, props):
    """Whether the user's action, the NLA or a driver animates any of ``props`` on ``target``."""
    return any(p in props for p, _ in list(user_channels(target)) + list(nla_channels(target)) + drivers(target))


def key_delta_locations(target, frames, animated_delta):
    """The delta location (K, 3) at each key time: evaluated when ``animated_delta`` (keys, NLA or a
    driver on it), else the static value. Raises ``Refused`` when Blender does not evaluate it."""
    if not target.has_deltas:
        return np.zeros((len(frames), 3))
    if animated_delta:
        refuse_unevaluated(target)
        return depsgraph.evaluated_values(target, frames, "delta_location", (3,))
    return np.tile(np.array(target.owner.delta_location, dtype=np.float64), (len(frames), 1))


def delta_locations(target, frames):
    """The delta location (K, 3) the user's stack gives at each key time ``frames``."""
    with evaluating_original(target):
        return key_delta_locations(target, frames, animated(target, ("delta_location",)))


def signed_columns(target, times=None):
    """Signs that turn the unit columns of ``target``'s local matrix into a rotation: the signs of
    its scale times delta scale (a mirrored object has an odd number of -1); (3,) from the
    current values, or (n, 3) evaluated at ``times`` (an animated scale may change sign)."""
    o = target.owner
    if times is None:
        scale = np.array(o.scale) * (np.array(o.delta_scale) if target.has_deltas else 1.0)
    else:
        scale = depsgraph.evaluated_values(target, times, "scale", (3,))
        if target.has_deltas:
            scale = scale * depsgraph.evaluated_values(target, times, "delta_scale", (3,))
    return np.where(scale < 0, -1.0, 1.0)


def evaluated_basis(target, times):
    """Local matrices (n, 4, 4) Blender evaluates for ``target`` at ``times`` (frames).

    Everything that animates the target's own transform counts: active action, NLA,
    drivers, deltas, static channels. The scene's frame is restored afterwards.
    """
    return depsgraph.evaluated_matrices(target, times, "matrix_basis")
