"""Actions, slots and F-curves on Blender 4.2 (legacy actions) and 4.4+ (slotted actions).

On 5.0 ``Action.fcurves`` is gone; curves live in a channelbag per action slot
(``Action.layers[…].strips[…].channelbag(slot)``, slotted actions from 4.4). This module finds, assigns, creates and
removes F-curves and actions; writing keys into them is :mod:`.keyframes`, reading
and evaluating them :mod:`.curves`.
"""

import bpy

__all__ = ["ROTATION_PATHS", "SLOTTED", "rotation_path", "action_fcurves", "slot_identifier", "find_fcurves", "object_fcurves",
           "assign_action", "ensure_action", "remove_fcurves", "ensure_fcurve"]

_ROT_PATH = {"QUATERNION": ("rotation_quaternion", 4), "AXIS_ANGLE": ("rotation_axis_angle", 4)}
ROTATION_PATHS = ("rotation_quaternion", "rotation_euler", "rotation_axis_angle")
SLOTTED = hasattr(bpy.types, "ActionSlot")


def rotation_path(mode):
    """``(data_path, length)`` of the rotation channel that rotation ``mode`` uses."""
    return _ROT_PATH.get(mode, ("rotation_euler", 3))


def _channelbag(action, slot_ident, ensure=False):
    if slot_ident is None:
        return None
    slot = next((s for s in action.slots if s.identifier == slot_ident), None)
    if slot is None:
        return None
    for layer in action.layers:
        for strip in layer.strips:
            bag = strip.channelbag(slot, ensure=ensure) if ensure else strip.channelbag(slot)
            if bag is not None:
                return bag
    return None


def action_fcurves(action, slot_ident=None):
    """F-curves of ``action`` (for the slot ``slot_ident`` on 4.4+)."""
    if action is None:
        return []
    if not SLOTTED:
        return list(action.fcurves)
    bag = _channelbag(action, slot_ident)
    return list(bag.fcurves) if bag is not None else []


def find_fcurves(action, slot_ident, data_path, width):
    """The F-curves ``data_path`` [0..width) of ``action`` (the slot ``slot_ident``'s on 4.4+), found by
    name, not by reading every curve: a list, or None where one of them is missing."""
    if action is None:
        return None
    pool = action.fcurves if not SLOTTED else getattr(_channelbag(action, slot_ident), "fcurves", None)
    found = [pool.find(data_path, index=i) for i in range(width)] if pool is not None else [None]
    return None if any(fc is None for fc in found) else found


def slot_identifier(idb):
    """Identifier of the action slot the ID ``idb`` uses (None on 4.2 or when unassigned)."""
    ad = idb.animation_data
    if not SLOTTED or ad is None or ad.action_slot is None:
        return None
    return ad.action_slot.identifier


def object_fcurves(idb):
    """F-curves of the action assigned to the ID ``idb`` (empty list when it has none)."""
    ad = idb.animation_data
    if ad is None or ad.action is None:
        return []
    return action_fcurves(ad.action, slot_identifier(idb))


def assign_action(idb, action, slot_ident=None):
    """Make ``action`` (or None) animate ``idb``, with the slot ``slot_ident`` on 4.4+."""
    ad = idb.animation_data or idb.animation_data_create()
    ad.action = action
    if SLOTTED and action is not None and slot_ident is not None:
        slot = next((s for s in action.slots if s.identifier == slot_ident), None)
        if slot is not None:
            ad.action_slot = slot


def ensure_action(idb, name):
    """The action animating ``idb``, created (named ``name``) if there is none."""
    ad = idb.animation_data or idb.animation_data_create()
    if ad.action is None:
        ad.action = bpy.data.actions.new(name)
    return ad.action


def remove_fcurves(idb, data_paths):
    """Remove ``idb``'s F-curves for ``data_paths`` from its assigned action."""
    ad = idb.animation_data
    if ad is None or ad.action is None:
        return
    if SLOTTED:
        bag = _channelbag(ad.action, slot_identifier(idb))
        if bag is None:
            return
        collection = bag.fcurves
    else:
        collection = ad.action.fcurves
    for fc in [fc for fc in collection if fc.data_path in data_paths]:
        collection.remove(fc)


def ensure_fcurve(idb, data_path, index, group):
    action = idb.animation_data.action
    if hasattr(action, "fcurve_ensure_for_datablock"):      # 4.4+: creates layer, strip, slot
        kw = {"group_name": group} if bpy.app.version >= (5, 0, 0) else {}
        fc = action.fcurve_ensure_for_datablock(idb, data_path, index=index, **kw)
        if bpy.app.version < (5, 0, 0) and fc.group is None:
            bag = _channelbag(action, slot_identifier(idb))
            grp = bag.groups.get(group) or bag.groups.new(group)
            fc.group = grp
        return fc
    fc = action.fcurves.find(data_path, index=index)          # 4.2 legacy
    return fc or action.fcurves.new(data_path, index=index, action_group=group)
