"""Comparison twins as true copies of the user's object, and their clean-up.

A twin is ``Object.copy()`` of the user's object: the same data, parent and parent
inverse, constraints, deltas, static channels, NLA tracks and drivers (those on a
rotation channel left out, since the twin's rotation is what is compared), with its
own copy of the user's original action. Only the rotation interpolation differs.
Twins are hidden from render, so they never change the user's render; the clip
code shows one at a time with :func:`render_only`.
"""

import bpy
import numpy as np

from ... import core
from ...problems import warning
from ..animation.target import Target
from ..animation.twin_marks import COLLECTION, source_name, twin_kind
from ..poses.key_list import copy_key_poses
from ..stack import sources
from ..stack.original import delta_quaternion, user_rotation_mode
from ..stack.readers import CHANGED
from .bone_twins import copy_rig
from .twin_copy import copy_with_own_action, own_rotation

__all__ = ["TWINS", "SMOOTHED", "PANELS", "twins_of", "panel_twins", "copy_object", "set_delta",
           "comparison_notes"]

# kind -> label; the order is the order of panels and rows everywhere.
TWINS = {"EULER": "Euler", "QUATERNION": "Quaternion", "SLERP": "SLERP", "SQUAD": "SQUAD"}
# The fifth twin Compare makes with Smooth above 0 (:mod:`.smoothing`): measured apart from the four
# (against the recording), but a clip panel like them, after them.
SMOOTHED = "SMOOTHED"
PANELS = dict(TWINS, SMOOTHED="Smoothed")
_ROTATION_DRIVEN = sources.ROTATION_PATHS + sources.DELTA_ROTATION_PATHS + ("rotation_mode",)


def twins_of(source):
    """The comparison twins of the object named ``source``: dict kind -> object, in :data:`TWINS` order."""
    coll = bpy.data.collections.get(COLLECTION)
    found = {twin_kind(o): o for o in (coll.objects if coll else ())
             if source_name(o) == source and twin_kind(o) in TWINS}
    return {k: found[k] for k in TWINS if k in found}


def panel_twins(source):
    """The twins of the object named ``source`` that the clip shows, one panel each: :func:`twins_of`
    and, when Compare made it (Smooth above 0), the Smoothed twin last (dict kind -> object)."""
    coll = bpy.data.collections.get(COLLECTION)
    smoothed = [o for o in (coll.objects if coll else ()) if source_name(o) == source and twin_kind(o) == SMOOTHED]
    return dict(twins_of(source), **({SMOOTHED: smoothed[0]} if smoothed else {}))


def copy_object(target, kind, label, coll):
    """A twin of ``target``'s object named ``"<name> <label>"`` in ``coll``, in the user's original
    state: a :class:`~..animation.target.Target`.

    A baked target is copied as it was before its bake (original action and slot,
    rotation mode, quaternion delta, static quaternion). The key poses are copied. A pose
    bone's twin is a copy of its armature (:func:`.bone_twins.copy_rig`).
    """
    if target.kind == "BONE":
        return copy_rig(target, kind, label, coll)
    obj, s = target.id, target.settings
    twin, ad = copy_with_own_action(target, kind, label, coll)
    own_rotation(ad, twin, obj, _ROTATION_DRIVEN, CHANGED, twin.constraints, user_rotation_mode(target))
    tt = Target(twin)
    ts = tt.settings
    if s.is_baked:
        tt.set_rotation_mode(s.original_rotation_mode or twin.rotation_mode)
        tt.owner.delta_rotation_quaternion = tuple(s.original_delta_quaternion)
        tt.owner.rotation_quaternion = tuple(s.original_rotation_quaternion)
    ts.is_baked, ts.flight_action, ts.original_action, ts.original_slot = False, None, None, ""
    ts.comparison = ""
    copy_key_poses(s.keys, ts.keys)
    return tt


def set_delta(twin, delta, mode):
    """Give the twin target ``twin`` the delta rotation ``delta`` (4,) in rotation ``mode``."""
    if not twin.has_deltas:
        return
    if mode == "QUATERNION":
        twin.owner.delta_rotation_quaternion = tuple(delta)
    elif mode in core.ORDERS:
        if not np.allclose(core.angle_between(delta_quaternion(twin, mode), delta), 0.0, atol=1e-9):
            twin.owner.delta_rotation_euler = tuple(core.to_euler(delta, mode))


def comparison_notes(target):
    """What the twins of ``target`` cannot show, or show differently: a list of warnings
    (:class:`~addon.problems.Problem`)."""
    notes = []
    constrained = sources.rotation_constraints(target)
    if constrained:
        notes.append(warning(f"constraints override the rotation of '{target.name}' ({', '.join(constrained)}): "
                             "every twin turns alike, so the comparison shows no difference in rotation",
                             *constrained))
    driven = [f"{p}[{i}]" for p, i in sources.drivers(target) if p in _ROTATION_DRIVEN]
    if driven:
        notes.append(warning(f"the twins leave out the driver on {', '.join(driven)}: "
                             "they interpolate the key poses instead", *driven))
    nla = [f"{p}[{i}]" for p, i in sources.nla_channels(target) if p in sources.ROTATION_PATHS]
    if nla:
        notes.append(warning(f"the twins replace the NLA rotation ({', '.join(nla)}) between key poses", *nla))
    return notes
