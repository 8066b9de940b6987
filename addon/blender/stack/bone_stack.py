"""What a pose bone's stack adds to an object's: IK chains and bone-only constraints.

A bone's key pose is its ``matrix_basis`` (the channels in its rest frame); its parent
chain, Inherit Rotation and the armature's transform act on it afterwards, so they are
kept at every key time as they are. Constraints act on the result: those on the bone
that override or change its rotation, and IK / Spline IK constraints on a bone further
down whose chain reaches this bone, still decide the rotation between key poses (kept at
every key time, warned by name, as for an object).
"""

__all__ = ["BONE_ROTATION_CONSTRAINTS", "bone_rotation_constraints", "chain_constraints"]

# Constraints on a bone that decide or change its rotation (beyond an object's).
BONE_ROTATION_CONSTRAINTS = {"IK", "SPLINE_IK", "STRETCH_TO", "KINEMATIC", "ARMATURE"}
_CHAIN = {"IK", "SPLINE_IK"}


def _chain(pose_bone, constraint):
    """The pose bones an IK or Spline IK ``constraint`` on ``pose_bone`` moves, owner first."""
    out, pb = [], pose_bone
    if constraint.type == "IK" and not constraint.use_tail:
        pb = pb.parent                               # without its tail, the chain starts at the parent
    count = constraint.chain_count
    while pb is not None and (count == 0 or len(out) < count):
        out.append(pb)
        pb = pb.parent
    return out


def chain_constraints(target):
    """``"NAME on 'BONE'"`` of each enabled IK / Spline IK on another bone whose chain moves ``target``."""
    out = []
    for pb in target.id.pose.bones:
        if pb.name == target.bone_name:
            continue
        for c in pb.constraints:
            if c.type in _CHAIN and not c.mute and c.influence > 0 and \
                    any(b.name == target.bone_name for b in _chain(pb, c)):
                out.append(f"{c.name} on '{pb.name}'")
    return out


def bone_rotation_constraints(target, types):
    """Names of the enabled constraints (of ``types`` or a bone's own kinds) on ``target``'s bone and
    of the IK chains that reach it."""
    own = [c.name for c in target.owner.constraints if (c.type in types or c.type in BONE_ROTATION_CONSTRAINTS)
           and not c.mute and c.influence > 0]
    return own + chain_constraints(target)
