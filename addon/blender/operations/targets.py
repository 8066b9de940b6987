"""What an operation works on, resolved once for the operators and the CLI: the targets, or the
one refusal that says why there are none.

The bones named (a script's, or the CLI's ``--bone``), else in Pose Mode the active bone (or
every selected one), else for an object carried by a bone the bone of its chain that turns it,
else the object. A comparison twin is refused: its keys are Compare's, not the user's.
"""

from ...names import unknown_name
from ...problems import Problem, refusal
from ..animation.bone_target import BoneTarget, selected_bones
from ..animation.target import Target
from ..animation.twin_marks import is_twin, source_name, source_of
from ..stack.carrier import carried_target
from .result import REFUSED, problem_of

__all__ = ["resolve", "compared", "twin_problem", "bones_problem"]


def twin_problem(obj):
    """The refusal of a comparison twin ``obj`` (None for any other object)."""
    if not is_twin(obj):
        return None
    src = source_name(obj)
    return refusal(f"'{obj.name}' is a comparison twin of '{src}': select '{src}' itself "
                   f"(Remove Comparison deletes the twins)", obj.name)


def _not_an_armature(obj, names, option):
    if option is None:
        return refusal(f"'{obj.name}' is a {obj.type.lower()}, not an armature: bones are named on an armature",
                       obj.name)
    if obj.parent is not None and obj.parent_type == "BONE":
        hint = (f"it rides bone '{obj.parent_bone}' of '{obj.parent.name}': leave out {option}, or give "
                f"--object {obj.parent.name!r}")
    else:
        hint = f"{option} names a bone of --object ARMATURE"
    return refusal(f"{option} {names[0]!r}: '{obj.name}' is a {obj.type.lower()}, not an armature; {hint}", names[0])


def bones_problem(obj, names, option=None, limit=200):
    """The refusal of bones ``names`` of ``obj`` (None when each is a bone of the armature ``obj``).
    ``option``: how the names were given (the CLI's ``--bone``), which the sentence names
    (then in at most ``limit`` characters)."""
    if obj.type != "ARMATURE":
        return _not_an_armature(obj, names, option)
    for n in names:
        if obj.pose.bones.get(n) is None:
            if option is None:
                return refusal(f"'{obj.name}' has no bone {n!r}", n)
            has = f": '{obj.name}' has no such bone"
            said = unknown_name("bone", option, n, [pb.name for pb in obj.pose.bones],
                                limit=limit - len(has) + len(": no such bone"))
            return refusal(said.replace(": no such bone", has, 1), n)
    return None


def _pose_mode(obj, selected):
    if selected:
        bones = selected_bones(obj)
        if not bones:
            return refusal(f"no bones of '{obj.name}' are selected: select the bones to work on")
        return [BoneTarget(obj, pb) for pb in bones]
    active = obj.data.bones.active
    if active is None or obj.pose.bones.get(active.name) is None:
        return refusal(f"'{obj.name}' has no active bone: click the bone to work on")
    return [BoneTarget(obj, active.name)]


def resolve(obj, bones=(), selected=False, what="the object to bake", option=None, limit=200):
    """The targets of ``obj`` (the active object, or the CLI's ``--object``): a list, or the
    :class:`~addon.problems.Problem` refusing it.

    ``bones``: names of bones of the armature ``obj`` (checked here, once); ``selected``: in Pose
    Mode every selected bone rather than the active one; ``what``: what the user is to select,
    for the refusal of no object; ``option``, ``limit``: how the bones were named (see
    :func:`bones_problem`).
    """
    if obj is None:
        return refusal(f"No active object: select {what}")
    problem = twin_problem(obj)
    if problem is None and bones:
        problem = bones_problem(obj, bones, option, limit)
    if problem is not None:
        return problem
    if bones:
        return [BoneTarget(obj, n) for n in dict.fromkeys(bones)]
    if obj.type == "ARMATURE" and obj.mode == "POSE":
        return _pose_mode(obj, selected)
    try:
        carrier = carried_target(obj)            # a camera on a bone: the bone that turns it
    except REFUSED as exc:
        return problem_of(exc)
    return [carrier or Target(obj)]


def compared(obj, bones=(), what="the compared object", option=None, limit=200):
    """The compared target of ``obj`` (a twin stands for its source; an armature or a carried
    object for its bone): a list of one target, or the refusal."""
    src = source_of(obj)
    if src is None:
        return refusal("No active object: select the flight's camera")
    if src is obj and (obj.type == "ARMATURE" or obj.parent_type == "BONE" or bones):
        found = resolve(obj, bones, what=what, option=option, limit=limit)
        return found if isinstance(found, Problem) else found[:1]
    return [Target(src)]
