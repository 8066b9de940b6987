"""The flight action of an armature's bones, and Restore of one bone.

Every baked bone of an armature plays one flight action, ``"<armature> Flight"``, a copy of
the user's action made at the first bone's bake (so every other bone, and the armature
object's own channels, keep animating exactly as in the user's action). Each bake writes
only its bone's channels there. Each baked bone remembers the user's action; Restore of
the last baked bone assigns it back (untouched, so exact), Restore of one bone while
others stay baked copies that bone's curves back from it.
"""

import bpy

from ..animation.actions import SLOTTED, action_fcurves, assign_action, remove_fcurves
from ..animation.keyframes import copy_curves

__all__ = ["new_flight_action", "ensure_bone_flight_action", "copy_back", "baked_siblings"]

# The bone channels a bake writes or removes in the flight action.
_WRITTEN = ("rotation_quaternion", "rotation_euler", "rotation_axis_angle", "rotation_mode", "location")


def new_flight_action(target):
    """Remember the user's action, slot and fake-user state in ``target``'s settings and make the
    flight action, a copy of that action named ``"<ID> Flight"`` (the user's kept with a fake user
    while unassigned); an object's and an armature's first bone's alike. Returns it."""
    s = target.settings
    original = target.action
    s.original_action = original
    s.original_slot = target.slot_identifier() or ""
    s.original_fake_user = bool(original and original.use_fake_user)
    flight = original.copy() if original else bpy.data.actions.new(f"{target.id.name} Flight")
    flight.name = f"{target.id.name} Flight"
    if original is not None:
        original.use_fake_user = True
    s.flight_action = flight
    return flight


def baked_siblings(target):
    """The other baked bones of ``target``'s armature that play the same flight action: settings list."""
    s = target.settings
    return [pb.qflight for pb in target.id.pose.bones
            if pb.name != target.bone_name and pb.qflight.is_baked and pb.qflight.flight_action is not None
            and pb.qflight.flight_action == (s.flight_action if s.is_baked else target.action)]


def ensure_bone_flight_action(target):
    """Assign the armature's flight action (shared with its other baked bones, else a new copy of the
    user's action) and put the bone in quaternion mode, its other rotation channels removed there."""
    s, o = target.settings, target.owner
    if not s.is_baked:
        s.original_rotation_quaternion = tuple(o.rotation_quaternion)
        s.original_location = tuple(o.location)
        s.original_rotation_mode = target.rotation_mode
        shared = baked_siblings(target)
        if shared:                                   # the armature already plays a bones' flight
            first = shared[0]
            s.original_action, s.original_slot = first.original_action, first.original_slot
            s.original_fake_user, s.flight_action = first.original_fake_user, first.flight_action
        else:
            new_flight_action(target)
        s.is_baked = True
    if target.action != s.flight_action:
        assign_action(target.id, s.flight_action, s.original_slot or None)
    remove_fcurves(target.id, tuple(target.path(p) for p in ("rotation_euler", "rotation_axis_angle",
                                                               "rotation_mode")))
    target.set_rotation_mode("QUATERNION")


def copy_back(target):
    """Put ``target``'s own curves of the user's action back into the shared flight action."""
    s = target.settings
    if target.action != s.flight_action:
        assign_action(target.id, s.flight_action, s.original_slot or None)
    remove_fcurves(target.id, tuple(target.path(p) for p in _WRITTEN))
    own = [fc for fc in action_fcurves(s.original_action, s.original_slot or None)
           if target.prop_of(fc) in _WRITTEN]
    for path in sorted({fc.data_path for fc in own}):
        grouped = [fc.group.name for fc in own if fc.data_path == path and fc.group]
        group = grouped[0] if grouped else "" if not SLOTTED else target.group   # 4.2: "" makes no group
        copy_curves(own, target.id, path, group)
    for src in own:                                  # what copy_curves does not carry
        dst = next(fc for fc in action_fcurves(s.flight_action, s.original_slot or None)
                   if fc.data_path == src.data_path and fc.array_index == src.array_index)
        _copy_rna(src, dst, skip=("data_path", "array_index", "group", "extrapolation"))
        for mod in src.modifiers:
            _copy_rna(mod, dst.modifiers.new(mod.type), skip=("type",))


def _copy_rna(src, dst, skip=()):
    """Copy the writable plain properties (numbers, booleans, enums, strings, arrays) of ``src`` to ``dst``."""
    for prop in src.bl_rna.properties:
        name = prop.identifier
        if prop.is_readonly or name in skip or name == "rna_type" or prop.type in ("POINTER", "COLLECTION"):
            continue
        try:
            setattr(dst, name, getattr(src, name))
        except (AttributeError, TypeError, ValueError):
            pass                                     # a property this curve or modifier does not take
