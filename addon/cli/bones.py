"""``--bone NAME`` (repeatable) beside ``--object ARMATURE``: which targets a command works on.

The bones are checked once, by :func:`addon.blender.operations.targets.resolve` (as the Flight
tab's operators check theirs); what is the command line's own is here: an armature is worked on
through its bones, and only a bone its animation keys can be captured.
"""

from ..blender.animation.bone_target import animated_bones
from ..blender.operations.targets import resolve
from ..names import names_line
from ..problems import Problem
from .errors import MESSAGE, CliError

__all__ = ["targets_of", "every_animated_bone", "capturable", "label", "compared_target"]


def _animated_line(head, animated):
    """``head`` + the animated bones, as many whole names as fit the line, then "and N more"."""
    return names_line(head + "(animated: ", animated, ")", limit=MESSAGE, kind="bone")


def targets_of(obj, names, command="bake"):
    """The targets of ``command`` on ``obj``: the bones ``--bone`` names (each once), else the bone
    that turns an object carried by a bone, else the object. Raises ``CliError``: ``--bone`` on an
    object that is not an armature, a bone that does not exist, an armature without ``--bone``."""
    if not names and obj.type == "ARMATURE":
        animated = animated_bones(obj)
        if not animated:
            raise CliError(f"--object {obj.name!r}: is an armature with no animated bones; key a bone and "
                           f"{command} it with --bone NAME")
        raise CliError(_animated_line(f"--object {obj.name!r}: is an armature; {command} its bones with --bone NAME ",
                                      animated))
    found = resolve(obj, names or (), option="--bone", limit=MESSAGE)
    if isinstance(found, Problem):
        raise CliError(found.sentence)
    return found


def every_animated_bone(obj, command="bake"):
    """``--all-bones``: a target for every bone of the armature ``obj`` its animation keys (rotation or
    location), in the armature's order. Raises ``CliError`` for an object that is not an armature or an
    armature with no animated bones."""
    if obj.type != "ARMATURE":
        raise CliError(f"--all-bones: '{obj.name}' is a {obj.type.lower()}, not an armature; give "
                       f"--object ARMATURE, or leave out --all-bones to {command} the object itself")
    animated = animated_bones(obj)
    if not animated:
        raise CliError(f"--all-bones: '{obj.name}' keys no rotation or location of any bone; key the bones, "
                       f"then {command} them")
    return targets_of(obj, animated, command)


def capturable(obj, targets):
    """``targets`` (bones of the armature ``obj`` to capture), checked: a bone its animation does not
    key is refused, naming the bones it does (``CliError``)."""
    if not targets:
        return targets
    animated = animated_bones(obj)
    for n in (t.bone_name for t in targets):
        if n not in animated:
            if not animated:
                raise CliError(f"--bone {n!r}: '{obj.name}' keys no rotation or location of any bone; "
                               f"key the bone, then bake it")
            raise CliError(_animated_line(f"--bone {n!r}: '{obj.name}' keys no rotation or location of it ",
                                          animated))
    return targets


def label(obj, target):
    """How the command's output names ``target`` of ``obj``: the object, a bone of it, or the bone
    that carries it."""
    if target.kind != "BONE":
        return f"'{obj.name}'"
    if target.id is obj:
        return f"'{obj.name}' bone '{target.bone_name}'"
    return f"'{obj.name}' (bone '{target.bone_name}' of '{target.id.name}')"


def compared_target(obj, names, command):
    """The target ``command`` (compare's outputs: render, report) works on: the first bone ``--bone``
    names, the bone that turns an object carried by a bone, or the object."""
    return targets_of(obj, names, command)[0]
