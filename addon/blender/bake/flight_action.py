"""The flight action a bake writes into, and Restore, which puts the user's animation back.

Non-destructive: the bake goes into its own action, a copy of the user's (so channels
other than rotation and location keep animating); the user's action is kept with a fake
user and remembered in the target's settings.
"""

import bpy

from ...problems import Refused, raise_refusals, refusal
from ..animation.actions import assign_action, remove_fcurves
from ..animation.twin_marks import remove_comparison
from ..stack import checks
from .bone_action import baked_siblings, copy_back, ensure_bone_flight_action, new_flight_action
from .live import unpark

__all__ = ["ensure_flight_action", "restore"]


def ensure_flight_action(target, delta):
    """Assign the target's flight action (created from its current action if needed) in
    quaternion mode, with the delta rotation carried over as the quaternion ``delta`` (a pose
    bone: the armature's flight action, shared by its baked bones; bones have no delta)."""
    if target.kind == "BONE":
        ensure_bone_flight_action(target)
        return
    s, o = target.settings, target.owner
    if not s.is_baked:
        s.original_delta_quaternion = tuple(o.delta_rotation_quaternion)
        s.original_rotation_quaternion = tuple(o.rotation_quaternion)
        s.original_location = tuple(o.location)
        s.original_rotation_mode = target.rotation_mode
        flight = new_flight_action(target)
        s.is_baked = True
        assign_action(target.id, flight, s.original_slot or None)
    elif target.action != s.flight_action:
        assign_action(target.id, s.flight_action, s.original_slot or None)
    # rotation_quaternion and location curves are rewritten in place; the user's other
    # rotation channels would only confuse whoever opens the flight action.
    remove_fcurves(target.id, tuple(target.path(p) for p in ("rotation_euler", "rotation_axis_angle", "rotation_mode")))
    o.delta_rotation_quaternion = tuple(delta)
    target.set_rotation_mode("QUATERNION")


def restore(target):
    """Put back the animation, rotation mode, static rotation values, quaternion delta and
    fake-user state the first bake replaced; the target's comparison twins are removed. A bone
    whose armature has other bones still baked gets its own curves copied back into the shared
    flight action (:func:`.bone_action.copy_back`); the last one gives the armature its action back."""
    s, o = target.settings, target.owner
    if not s.is_baked:
        raise Refused([refusal(f"'{target.name}' has no bake to restore", target.name)])
    raise_refusals([checks.editable_problem(target)])
    unpark(target)                               # Live off: the ordinary baked layout first
    s.live = False
    original, flight = s.original_action, s.flight_action
    if target.kind == "BONE" and baked_siblings(target):
        copy_back(target)
    else:
        assign_action(target.id, original, s.original_slot or None)
        if original is None and target.animation_data is not None:
            target.animation_data.action = None
        if original is not None:
            original.use_fake_user = s.original_fake_user
    target.set_rotation_mode(s.original_rotation_mode or target.rotation_mode)
    if target.kind != "BONE":                    # pose bones have no delta rotation
        o.delta_rotation_quaternion = tuple(s.original_delta_quaternion)
    o.rotation_quaternion = tuple(s.original_rotation_quaternion)
    o.location = tuple(s.original_location)
    s.is_baked = False
    s.flight_fingerprint = ""
    s.flight_action = None
    s.original_action = None
    if flight is not None and flight.users == 0:
        bpy.data.actions.remove(flight)
    remove_comparison(target.name)
