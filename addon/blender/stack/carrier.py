"""An object carried by a bone (``parent_type`` BONE, a camera on a pan/tilt head or a crane arm):
the bone that turns it is what a bake writes.

The object's world rotation is ``A · B · K``: ``B`` the carrying chain's rotating bone's
local rotation, ``A`` and ``K`` what stays fixed before and after it (the armature, the rest
pose, the other bones of the chain, the object's own rotation). SLERP and SQUAD commute
with fixed rotations on either side, so baking ``B`` makes the object's world rotation
follow the method between its key poses. That holds while one thing of the chain rotates:
when several do (two bones, or a bone and the armature's own rotation), the refusal names
them. An object that keys its own rotation stays the target itself (as any parented object).
"""

from ...problems import Refused, refusal
from ..animation.bone_target import BoneTarget
from ..animation.target import Target
from . import sources

__all__ = ["carried_target"]

_TURNS = (*sources.ROTATION_PATHS, "rotation_mode")


def _rotates(target):
    return sources.animated(target, _TURNS) or target.settings.is_baked


def carried_target(obj):
    """The :class:`BoneTarget` of the bone that turns ``obj`` (an object carried by a bone), or None
    when ``obj`` is not carried by a bone, keys its own rotation, or no bone of its chain rotates
    (``obj`` itself is then the target). Raises :class:`~addon.problems.Refused` when more than one thing of the chain rotates."""
    rig = obj.parent
    if rig is None or obj.parent_type != "BONE" or rig.type != "ARMATURE" or rig.pose is None:
        return None
    carrier = rig.pose.bones.get(obj.parent_bone)
    if carrier is None or _rotates(Target(obj)):     # its own rotation keys: the object is the target
        return None
    chain = [carrier, *carrier.parent_recursive]
    turning = [pb.name for pb in chain if _rotates(BoneTarget(rig, pb))]
    if not turning:
        return None
    others = [f"'{rig.name}' itself"] if _rotates(Target(rig)) else []
    if len(turning) == 1 and not others:
        target = BoneTarget(rig, turning[0])
        target.via = obj                          # its twins look through their copies of obj
        return target
    names = ", ".join([f"bone '{n}'" for n in turning] + others)
    bones = " ".join(f"--bone {n!r}" for n in turning)
    raise Refused([refusal(
        f"'{obj.name}' rides bone '{carrier.name}' of '{rig.name}', and {names} turn it: bake the bones "
        f"on the armature (bake --object {rig.name!r} {bones})", *turning)])
