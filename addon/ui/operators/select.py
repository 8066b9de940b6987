"""qflight.select_named: select what a refusal or warning names (the Flight tab's Problems box).

A name is, in this order: a bone of the active armature (``BONE`` or ``ARMATURE:BONE``), a
constraint of the target, a channel of the target (``path[index]``, as the Problems name them:
its F-curves in the target's action, or its driver), or an object of the view layer.
"""

import re

import bpy

from ...blender.animation.actions import action_fcurves
from ...blender.operations import targets as operation_targets
from ...problems import Problem

__all__ = ["QFLIGHT_OT_select_named", "named", "target_of"]

# "rotation_euler[2]", "rotation_mode", "rotation_euler[0] (reads self.rotation_euler)"
_CHANNEL = re.compile(r"^([A-Za-z_]\w*)(?:\[(\d+)\])?(?: \(.*\))?$")


def target_of(obj):
    """The target the Flight tab flies for ``obj`` (its active bone in Pose Mode, the bone that turns a
    carried object, else the object), or None."""
    found = operation_targets.resolve(obj) if obj is not None else None
    return None if found is None or isinstance(found, Problem) else found[0]


def _bone(obj, name):
    if obj is None or obj.type != "ARMATURE" or obj.pose is None:
        return None
    rig, _, bone = name.partition(":")
    return obj.pose.bones.get(name) or (obj.pose.bones.get(bone) if bone and rig == obj.name else None)


def _channel_curves(target, name):
    """The F-curves (keys, then drivers) of ``target``'s channel ``name``: a list."""
    m = _CHANNEL.match(name)
    ad = target.animation_data if target is not None else None
    if m is None or ad is None:
        return []
    path, index = target.path(m.group(1)), None if m.group(2) is None else int(m.group(2))
    pool = list(action_fcurves(target.action, target.slot_identifier())) if target.action else []
    pool += list(ad.drivers)
    return [fc for fc in pool if fc.data_path == path and (index is None or fc.array_index == index)]


def named(obj, target, name, view_layer):
    """What ``name`` stands for: ``(kind, thing)`` with kind ``BONE`` (a pose bone), ``CONSTRAINT``,
    ``CHANNEL`` (a list of F-curves) or ``OBJECT``; or None when it is none of them here."""
    pb = _bone(obj, name)
    if pb is not None:
        return "BONE", pb
    owner = target.owner if target is not None else None
    c = owner.constraints.get(name) if owner is not None else None
    if c is not None:
        return "CONSTRAINT", c
    curves = _channel_curves(target, name)
    if curves:
        return "CHANNEL", curves
    o = view_layer.objects.get(name) if view_layer is not None else None
    return ("OBJECT", o) if o is not None else None


def _select_bone(pb):
    for other in pb.id_data.pose.bones:
        if hasattr(other, "select"):                 # 5.0: selection is the pose bone's
            other.select = other == pb
        else:
            other.bone.select = other == pb
    pb.id_data.data.bones.active = pb.bone


def _select_curves(target, curves):
    ad = target.animation_data
    pool = list(action_fcurves(target.action, target.slot_identifier())) if target.action else []
    for fc in pool + list(ad.drivers):
        fc.select = False
    for fc in curves:
        fc.select, fc.hide = True, False


class QFLIGHT_OT_select_named(bpy.types.Operator):
    """Select what a refusal or warning names: the bone (made active), the object (made active), the constraint (made active) or the channel's F-curves (for the Graph Editor)"""
    bl_idname = "qflight.select_named"
    bl_label = "Select Named"
    bl_options = {"REGISTER", "UNDO"}

    name: bpy.props.StringProperty(name="Name", options={"SKIP_SAVE"},
                                   description="The bone, constraint, channel (path[index]) or object to select")

    def execute(self, context):
        obj, view_layer = context.active_object, context.view_layer
        target = target_of(obj)
        found = named(obj, target, self.name, view_layer)
        if found is None:
            self.report({"WARNING"}, f"nothing named {self.name!r} to select here")
            return {"CANCELLED"}
        kind, thing = found
        if kind == "BONE":
            _select_bone(thing)
            self.report({"INFO"}, f"Selected bone '{thing.name}' of '{obj.name}'")
        elif kind == "CONSTRAINT":
            for c in target.owner.constraints:          # (setting one active leaves the others so)
                c.active = c == thing
            thing.show_expanded = True
            if target.kind == "BONE":
                _select_bone(target.owner)
            self.report({"INFO"}, f"Constraint '{thing.name}' of '{target.name}' is active (Constraints tab)")
        elif kind == "CHANNEL":
            _select_curves(target, thing)
            if target.kind == "BONE":
                _select_bone(target.owner)
            self.report({"INFO"}, f"Selected the F-curve{'s' if len(thing) > 1 else ''} of {self.name} "
                                  f"of '{target.name}' (Graph Editor)")
        else:
            if thing != obj and obj is not None and obj.mode != "OBJECT":
                self.report({"ERROR"}, f"leave {obj.mode.title().replace('_', ' ')} Mode to select '{thing.name}'")
                return {"CANCELLED"}
            for o in view_layer.objects:
                o.select_set(o == thing)
            view_layer.objects.active = thing
            self.report({"INFO"}, f"Selected '{thing.name}'")
        return {"FINISHED"}
