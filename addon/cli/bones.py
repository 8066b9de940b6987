"""``--bone NAME`` (repeatable) beside ``--object ARMATURE``: which bones a command works on."""

from ..blender.animation.bone_target import BoneTarget, animated_bones
from ..blender.animation.target import Target
from ..blender.stack.carrier import carried_target
from ..names import names_line, unknown_name
from .errors import MESSAGE, CliError

__all__ = ["bones_of", "capturable", "flown", "compared_target", "named"]


def _animated_line(head, animated):
    """``head`` + the animated bones, as many whole names as fit the line, then "and N more"."""
    return names_line(head + "(animated: ", animated, ")", limit=MESSAGE, kind="bone")


def bones_of(obj, names, command="bake"):
    """The checked bone names for ``obj`` (None: the object itself is the target). Raises ``CliError``:
    ``--bone`` on an object that is not an armature, a bone that does not exist, an armature
    without ``--bone``."""
    if names:
        if obj.type != "ARMATURE":
            rides = (f"it rides bone '{obj.parent_bone}' of '{obj.parent.name}': leave out --bone, or give "
                     f"--object {obj.parent.name!r}") if obj.parent is not None and obj.parent_type == "BONE" else \
                "--bone names a bone of --object ARMATURE"
            raise CliError(f"--bone {names[0]!r}: '{obj.name}' is a {obj.type.lower()}, not an armature; {rides}")
        for n in names:
            if obj.pose.bones.get(n) is None:
                has = f": '{obj.name}' has no such bone"
                said = unknown_name("bone", "--bone", n, [pb.name for pb in obj.pose.bones],
                                    limit=MESSAGE - len(has) + len(": no such bone"))
                raise CliError(said.replace(": no such bone", has, 1))
        return list(dict.fromkeys(names))
    if obj.type == "ARMATURE":
        animated = animated_bones(obj)
        if not animated:
            raise CliError(f"--object {obj.name!r}: is an armature with no animated bones; key a bone and "
                           f"{command} it with --bone NAME")
        raise CliError(_animated_line(f"--object {obj.name!r}: is an armature; {command} its bones with --bone NAME ",
                                      animated))
    return None


def capturable(obj, names):
    """``names`` (bones of the armature ``obj`` to capture), checked: a bone its animation does not
    key is refused, naming the bones it does (``CliError``)."""
    if not names:
        return names
    animated = animated_bones(obj)
    for n in names:
        if n not in animated:
            if not animated:
                raise CliError(f"--bone {n!r}: '{obj.name}' keys no rotation or location of any bone; "
                               f"key the bone, then bake it")
            raise CliError(_animated_line(f"--bone {n!r}: '{obj.name}' keys no rotation or location of it ",
                                          animated))
    return names


def flown(obj):
    """``(settings, label)`` of what a command on ``obj`` flies: the object's own, or, for an object
    carried by a bone, that bone's (a refusal there is a ``CliError``)."""
    try:
        carrier = carried_target(obj)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    if carrier is None:
        return obj.qflight, f"'{obj.name}'"
    return carrier.settings, f"'{obj.name}' (bone '{carrier.bone_name}' of '{carrier.id.name}')"


def compared_target(obj, names, command):
    """The target ``command`` (compare's outputs: render, report) works on: the bone ``--bone`` names,
    the bone that turns an object carried by a bone, or the object."""
    bones = bones_of(obj, names, command)
    if bones:
        return BoneTarget(obj, bones[0])
    try:
        carrier = carried_target(obj)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    return carrier or Target(obj)


def named(target, names):
    """The operator keyword naming ``target``'s bone when ``--bone`` was given (else {})."""
    return {"bones": [{"name": target.bone_name}]} if names and target.kind == "BONE" else {}
