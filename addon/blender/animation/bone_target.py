"""A pose bone as a target: the armature's action animates it, the pose bone holds its channels.

``id`` is the armature object (its action, NLA and drivers animate the bone), ``owner``
the pose bone (location, rotation_*, scale; bones have no delta transforms), each
channel's data path is ``pose.bones["NAME"].prop`` in the armature's action, the Flight
settings are ``PoseBone.qflight``. The key pose is the bone's ``matrix_basis`` (its own
T·R·S in its rest frame); its world matrix is ``armature.matrix_world @ pose_bone.matrix``
(as Blender's ``PoseBone.matrix`` is in armature space).
"""

import bpy
import numpy as np

from ...problems import Refused, refusal
from .actions import action_fcurves, slot_identifier
from .target import Target
from .twin_marks import TWIN_BONE, TWIN_RIG, is_twin, source_of

__all__ = ["BoneTarget", "bone_path_prefix", "bone_selected", "selected_bones", "animated_bones", "twin_target",
           "source_target"]


def bone_path_prefix(name):
    """The data path prefix of pose bone ``name``'s channels: ``pose.bones["NAME"].``."""
    return f'pose.bones["{bpy.utils.escape_identifier(name)}"].'


def bone_selected(pose_bone):
    """Whether ``pose_bone`` is selected (``pose_bone.select`` on 5.0, ``bone.select`` before)."""
    return bool(pose_bone.select if hasattr(pose_bone, "select") else pose_bone.bone.select)


def selected_bones(armature):
    """The selected pose bones of ``armature`` (an object), in the pose's order."""
    return [pb for pb in armature.pose.bones if bone_selected(pb)] if armature.pose else []


def animated_bones(armature):
    """Names of the bones of ``armature`` whose rotation or location its action (or NLA) keys: a list."""
    ad = armature.animation_data
    if ad is None or armature.pose is None:
        return []
    curves = list(action_fcurves(ad.action, slot_identifier(armature))) if ad.action else []
    for track in (ad.nla_tracks if ad.use_nla else ()):
        for strip in track.strips:
            slot = getattr(strip, "action_slot", None)
            curves += action_fcurves(strip.action, slot.identifier if slot else None) if strip.action else []
    paths = {fc.data_path for fc in curves}
    out = []
    for pb in armature.pose.bones:
        prefix = bone_path_prefix(pb.name)
        if any(p.startswith(prefix) and p[len(prefix):].startswith(("rotation_", "location")) for p in paths):
            out.append(pb.name)
    return out


class BoneTarget(Target):
    """A pose bone of an armature object.

    Parameters
    ----------
    armature : bpy.types.Object
        The armature object.
    bone : str or bpy.types.PoseBone
        The bone (its name, or the pose bone).
    """

    kind = "BONE"
    has_deltas = False

    def __init__(self, armature, bone):
        if armature is None or armature.type != "ARMATURE":
            raise Refused([refusal(f"'{getattr(armature, 'name', None)}' is no armature: a bone needs its armature",
                                   *([armature.name] if armature is not None else []))])
        name = bone if isinstance(bone, str) else bone.name
        pb = armature.pose.bones.get(name)
        if pb is None:
            raise Refused([refusal(f"'{armature.name}' has no bone {name!r}", name)])
        self.id = armature
        self.owner = pb
        self.bone_name = name
        self._prefix = bone_path_prefix(name)

    def __hash__(self):
        return hash((self.kind, self.id.name, self.bone_name))

    def __eq__(self, other):
        return isinstance(other, BoneTarget) and other.id == self.id and other.bone_name == self.bone_name

    @property
    def name(self):
        """``ARMATURE:BONE``, as messages name the bone."""
        return f"{self.id.name}:{self.bone_name}"

    @property
    def group(self):
        """The F-curve group of the bone's channels (Blender's keying groups them by bone)."""
        return self.bone_name

    # channels -----------------------------------------------------------------------------
    def path(self, prop):
        return self._prefix + prop

    def prop_of(self, fcurve):
        """The bone's channel ``fcurve`` animates (``'rotation_quaternion'`` …), or None (another bone's,
        or the armature object's own)."""
        path = fcurve.data_path
        return path[len(self._prefix):] if path.startswith(self._prefix) else None

    def own(self, curves, *props):
        """The ``curves`` that animate this bone (only those on ``props``, when given): a list (one
        read of each curve's path: an armature's action holds every bone's curves)."""
        if props:
            paths = {self._prefix + p for p in props}
            return [fc for fc in curves if fc.data_path in paths]
        return [fc for fc in curves if fc.data_path.startswith(self._prefix)]

    # evaluation ---------------------------------------------------------------------------
    def evaluated(self, depsgraph):
        """The evaluated armature's pose bone."""
        return self.id.evaluated_get(depsgraph).pose.bones[self.bone_name]

    def world_matrix(self, evaluated):
        """``armature.matrix_world @ pose_bone.matrix`` of an evaluated (or original) pose bone."""
        return evaluated.id_data.matrix_world @ evaluated.matrix

    def parent_matrix(self):
        """The 4×4 matrix that takes the bone's local pose (``matrix_basis``) to world space, now:
        the armature, the rest pose, the parent chain and the constraints as they are at this moment."""
        pb = self.owner
        world = np.array(self.id.matrix_world) @ np.array(pb.matrix)
        return world @ np.linalg.inv(np.array(pb.matrix_basis))


def twin_target(obj):
    """The target a comparison twin (or any object) stands for: the compared bone of a twin armature,
    else the object."""
    bone = obj.get(TWIN_BONE)
    return BoneTarget(obj, bone) if bone else Target(obj)


def source_target(twin):
    """The user's target the comparison twin ``twin`` is a twin of: the compared bone of the user's armature,
    or the user's object; None when it is gone from the file (or ``twin`` is no twin)."""
    bone = twin.get(TWIN_BONE) if is_twin(twin) else None
    if bone:
        rig = bpy.data.objects.get(twin.get(TWIN_RIG) or "")
        ok = rig is not None and rig.type == "ARMATURE" and rig.pose.bones.get(bone) is not None
        return BoneTarget(rig, bone) if ok else None
    source = source_of(twin) if is_twin(twin) else None
    return Target(source) if source is not None and not is_twin(source) else None
