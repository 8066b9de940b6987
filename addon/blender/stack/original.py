"""The user's own animation while a bake is in place: one home for it.

After a bake the target plays its flight action in quaternion mode; what the user
made (their action and slot, rotation mode, delta and static values) is remembered in
the target's settings (``qflight``). Capture, the planner, the Gimbal check, Compare
and the report all read the user's animation through this module.
"""

from contextlib import contextmanager

import bpy
import numpy as np

from ... import core
from ..animation.actions import action_fcurves, assign_action

__all__ = ["user_curves", "user_rotation_mode", "user_action", "evaluating_original", "delta_quaternion",
           "user_delta"]


def user_action(target):
    """``(action or None, slot identifier or None)`` of the user's own animation."""
    s = target.settings
    if s.is_baked:
        return s.original_action, s.original_slot or None
    return target.action, target.slot_identifier()


def user_curves(target):
    """The F-curves of the user's own action that animate ``target`` (the remembered original while baked)."""
    return target.own(action_fcurves(*user_action(target)))


def user_rotation_mode(target):
    """The rotation mode of the user's own animation (the one before a bake)."""
    s = target.settings
    return (s.original_rotation_mode or target.rotation_mode) if s.is_baked else target.rotation_mode


def delta_quaternion(target, mode=None):
    """The delta rotation ``D`` (4,) that rotation ``mode`` (default: the target's) applies."""
    mode = mode or target.rotation_mode
    o = target.owner
    if not target.has_deltas:                # a pose bone has no delta transform
        return np.array([1.0, 0.0, 0.0, 0.0])
    if mode == "QUATERNION":
        return core.normalize(np.array(o.delta_rotation_quaternion, dtype=np.float64))
    if mode == "AXIS_ANGLE":                 # Blender keeps no editable axis-angle delta
        return np.array([1.0, 0.0, 0.0, 0.0])
    return core.from_euler(np.array(o.delta_rotation_euler, dtype=np.float64), mode)


def user_delta(target):
    """The user's delta rotation (4,) in quaternion form (what a baked target carries)."""
    if target.settings.is_baked and target.has_deltas:
        return core.normalize(np.array(target.owner.delta_rotation_quaternion, dtype=np.float64))
    return delta_quaternion(target, user_rotation_mode(target))


@contextmanager
def evaluating_original(target):
    """While in the block, a baked ``target`` evaluates its user's original animation."""
    s = target.settings
    if not s.is_baked:
        yield
        return
    o = target.owner
    deltas = target.has_deltas
    baked = (target.action, target.slot_identifier(), target.rotation_mode,
             tuple(o.delta_rotation_quaternion) if deltas else None)
    try:
        assign_action(target.id, s.original_action, s.original_slot or None)
        if s.original_action is None and target.animation_data is not None:
            target.animation_data.action = None
        target.set_rotation_mode(s.original_rotation_mode or target.rotation_mode)
        if deltas:
            o.delta_rotation_quaternion = tuple(s.original_delta_quaternion)
        yield
    finally:
        assign_action(target.id, baked[0], baked[1])
        target.set_rotation_mode(baked[2])
        if deltas:
            o.delta_rotation_quaternion = baked[3]
        scene = bpy.context.scene
        scene.frame_set(scene.frame_current, subframe=scene.frame_subframe)   # the bake's values again
