"""Twins of a pose bone: copies of the armature object, with the objects it carries and deforms.

A bone's twin is ``Object.copy()`` of the armature (the same armature data and rest pose,
the pose's constraints, NLA and drivers), with its own copy of the user's action: every
other bone animates as in the user's action; only the compared bone's rotation
interpolation differs. The objects the armature carries (children, parent type Bone or
Object) and the meshes it deforms (an Armature modifier) are copied too and follow the
twin, so the clip and the figures show the twin's rig as the user's. The twin armature
carries :data:`..animation.twin_marks.TWIN_BONE` (the compared bone), the copies
:func:`..animation.twin_marks.mark_part`.
"""

import bpy

from ..animation.bone_target import BoneTarget
from ..animation.twin_marks import TWIN_BONE, TWIN_RIG, is_twin, mark_part, mark_view
from ..poses.key_list import copy_key_poses
from ..stack import sources
from ..stack.original import user_rotation_mode
from ..stack.readers import CHANGED
from .twin_copy import copy_with_own_action, own_rotation

__all__ = ["copy_rig", "carried_objects"]


def carried_objects(rig):
    """Objects ``rig`` carries (its children) or deforms (an Armature modifier on it), not twins."""
    out = [o for o in bpy.data.objects if o.parent == rig and not is_twin(o)]
    out += [o for o in bpy.data.objects if o not in out and o.parent != rig and not is_twin(o)
            and any(m.type == "ARMATURE" and m.object == rig for m in getattr(o, "modifiers", ()))]
    return out


def _copy_parts(rig, twin, coll):
    for obj in carried_objects(rig):
        part = obj.copy()
        part.name = f"{obj.name} {twin.name}"
        coll.objects.link(part)
        mark_part(part, twin, obj)
        part.hide_render = True
        if obj.parent == rig:
            part.parent = twin
            part.matrix_parent_inverse = obj.matrix_parent_inverse.copy()
        for m in getattr(part, "modifiers", ()):
            if m.type == "ARMATURE" and m.object == rig:
                m.object = twin


def _fresh_settings(twin, target):
    """Every bone of the twin unbaked, without key poses, but the compared bone's (the source's)."""
    s = target.settings
    for pb in twin.pose.bones:
        ts = pb.qflight
        ts.is_baked, ts.flight_action, ts.original_action, ts.original_slot = False, None, None, ""
        ts.comparison, ts.flight_fingerprint = "", ""
        ts.keys.clear()
    copy_key_poses(s.keys, twin.pose.bones[target.bone_name].qflight.keys)


def copy_rig(target, kind, label, coll):
    """A twin of the bone ``target``: a copy of its armature named ``"<armature>:<bone> <label>"`` in
    ``coll``, in the user's original state, with copies of what the armature carries; a
    :class:`BoneTarget`."""
    rig, s = target.id, target.settings
    twin, ad = copy_with_own_action(target, kind, label, coll)
    twin[TWIN_BONE], twin[TWIN_RIG] = target.bone_name, rig.name
    tt = BoneTarget(twin, target.bone_name)
    rotation = tuple(tt.path(p) for p in (*sources.ROTATION_PATHS, "rotation_mode"))
    own_rotation(ad, twin, rig, rotation, tuple(tt.path(c) for c in CHANGED), tt.owner.constraints,
                 user_rotation_mode(target))
    if s.is_baked:
        tt.set_rotation_mode(s.original_rotation_mode or tt.rotation_mode)
        tt.owner.rotation_quaternion = tuple(s.original_rotation_quaternion)
    _fresh_settings(twin, target)
    _copy_parts(rig, twin, coll)
    if target.via is not None and target.via.type == "CAMERA":
        mark_view(twin, target.via)
    return tt
