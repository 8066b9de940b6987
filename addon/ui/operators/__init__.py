"""Operators: thin adapters that read properties, build one options object, call the library and
report (refusals and warnings one way: :func:`report_problems`)."""

import bpy

from ...blender.animation.bone_target import BoneTarget, selected_bones
from ...blender.animation.target import Target
from ...blender.stack.carrier import carried_target
from ...blender.animation.twin_marks import is_twin, source_name
from ...problems import Refused, Problem, refusal, warning

__all__ = ["poll_active_object", "twin_refused", "file_path_options", "report_problems", "report_error",
           "active_target", "operation_targets", "bone_names"]


def poll_active_object(cls, context):
    """Shared ``poll``: the operators act on the active object."""
    if context.active_object is None:
        cls.poll_message_set("No active object")
        return False
    return True


def report_problems(op, problems):
    """Report each :class:`~addon.problems.Problem` (or plain sentence, as a warning) of ``problems``:
    refusals as ERROR, warnings as WARNING."""
    for p in problems:
        p = p if isinstance(p, Problem) else warning(str(p))
        op.report({"ERROR"} if p.refuses else {"WARNING"}, p.sentence)


def report_error(op, exc):
    """Report a refusal (``ValueError``, ``Refused``, a file error) as the operator's one ERROR line;
    returns ``{'CANCELLED'}``."""
    problems = exc.problems[:1] if isinstance(exc, Refused) else [refusal(str(exc).strip().splitlines()[0]
                                                                          if str(exc).strip() else type(exc).__name__)]
    report_problems(op, problems)
    return {"CANCELLED"}


def twin_refused(op, obj):
    """Report and return True when ``obj`` is a comparison twin: its keys are Compare's, not the user's."""
    if is_twin(obj):
        src = source_name(obj)
        op.report({"ERROR"}, f"'{obj.name}' is a comparison twin of '{src}': "
                             f"select '{src}' itself (Remove Comparison deletes the twins)")
        return True
    return False


def active_target(op, context, what="the object to bake"):
    """The :class:`~addon.blender.animation.target.Target` of the active object (reported and None
    when there is none, or when it is a comparison twin)."""
    obj = context.active_object
    if obj is None:
        op.report({"ERROR"}, f"No active object: select {what}")
        return None
    return None if twin_refused(op, obj) else Target(obj)


def file_path_options():
    """``options`` of a FILE_PATH property that takes Blender's ``//`` (the option exists from 4.5 on;
    without it 4.5+ warns about every ``//`` path)."""
    return {"PATH_SUPPORTS_BLEND_RELATIVE"} if bpy.app.version >= (4, 5, 0) else set()


def bone_names(op):
    """The bone names an operator's ``bones`` collection property holds (a script's or the CLI's)."""
    return [b.name for b in op.bones] if hasattr(op, "bones") else []


def _bone_targets(obj, names):
    if obj.type != "ARMATURE":
        raise ValueError(f"'{obj.name}' is a {obj.type.lower()}, not an armature: bones are named on an armature")
    missing = [n for n in names if obj.pose.bones.get(n) is None]
    if missing:
        raise ValueError(f"'{obj.name}' has no bone {missing[0]!r}")
    return [BoneTarget(obj, n) for n in dict.fromkeys(names)]


def operation_targets(op, context, selected=False, what="the object to bake"):
    """The targets an operator works on (reported and None when there are none):

    the bones named by ``op.bones`` on the active armature; in Pose Mode the active bone
    (``selected``: every selected bone of the active armature); for an object carried by a
    bone, the bone of its chain that turns it; else the active object.
    """
    obj = context.active_object
    if obj is None:
        op.report({"ERROR"}, f"No active object: select {what}")
        return None
    if twin_refused(op, obj):
        return None
    names = bone_names(op)
    try:
        if names:
            return _bone_targets(obj, names)
        if obj.type == "ARMATURE" and obj.mode == "POSE":
            if selected:
                bones = selected_bones(obj)
                if not bones:
                    raise ValueError(f"no bones of '{obj.name}' are selected: select the bones to work on")
                return [BoneTarget(obj, pb) for pb in bones]
            active = obj.data.bones.active
            if active is None or obj.pose.bones.get(active.name) is None:
                raise ValueError(f"'{obj.name}' has no active bone: click the bone to work on")
            return [BoneTarget(obj, active.name)]
        carrier = carried_target(obj)            # a camera on a bone: the bone that turns it
    except ValueError as exc:
        return report_error(op, exc) and None
    return [carrier or Target(obj)]
