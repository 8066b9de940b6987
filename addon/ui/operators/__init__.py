"""Operators: thin adapters that read properties, build one options object, call the operation
(:mod:`addon.blender.operations`) and report its problems one way (:func:`report_problems`).

What the target operators share is written once: the ``bones`` property and the target
resolution (:class:`TargetOperator`), ``selected_bones`` (:class:`SelectedBonesOperator`), as
glTF-Blender-IO shares its exporter properties in a mixin.
"""

import bpy

from ...blender.operations import targets as operation_targets
from ...blender.operations.result import store_problems
from ...problems import Problem, warning
from ..properties import QFLIGHT_PG_bone_name

__all__ = ["poll_active_object", "file_path_options", "report_problems", "report_result", "bone_names",
           "TargetOperator", "SelectedBonesOperator"]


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


def report_result(op, result):
    """Report an operation's result: its refusal alone when refused (returns ``{'CANCELLED'}``),
    else its warnings (returns None: the operator goes on to report what it did). Either way they are
    kept on the targets worked on, for the Flight tab's Problems box."""
    store_problems(getattr(result, "targets", None) or getattr(op, "_qflight_targets", ()),
                   [result.refusal] if result.refused else result.problems, op.bl_label)
    if result.refused:
        report_problems(op, [result.refusal])
        return {"CANCELLED"}
    report_problems(op, result.problems)
    return None


def file_path_options():
    """``options`` of a FILE_PATH property that takes Blender's ``//`` (the option exists from 4.5 on;
    without it 4.5+ warns about every ``//`` path)."""
    return {"PATH_SUPPORTS_BLEND_RELATIVE"} if bpy.app.version >= (4, 5, 0) else set()


def bone_names(op):
    """The bone names an operator's ``bones`` collection property holds (a script's or the CLI's)."""
    return [b.name for b in op.bones] if hasattr(op, "bones") else []


class TargetOperator:
    """Mixin of the operators that work on the active object's targets: the ``bones`` a script
    names, and :meth:`targets` (resolved by :func:`addon.blender.operations.targets.resolve`)."""

    # what the user is to select when nothing is active ("No active object: select ...")
    target_what = "the object to bake"

    bones: bpy.props.CollectionProperty(
        type=QFLIGHT_PG_bone_name, options={"SKIP_SAVE"},
        description="Bones of the active armature to work on (a script's; default: Pose Mode's active bone)")

    def targets(self, context, compared=False):
        """The targets (a list), or None after the refusal's ERROR report. ``compared``: the compared
        target of a comparison (a twin stands for its source)."""
        obj = context.active_object
        if compared:
            found = operation_targets.compared(obj, bone_names(self), self.target_what)
        else:
            found = operation_targets.resolve(obj, bone_names(self), getattr(self, "selected_bones", False),
                                              self.target_what)
        if isinstance(found, Problem):
            report_problems(self, [found])
            return None
        self._qflight_targets = found             # what report_result keeps the problems on
        return found


class SelectedBonesOperator(TargetOperator):
    """:class:`TargetOperator` that works on every selected bone in Pose Mode when asked."""

    selected_bones: bpy.props.BoolProperty(
        name="Selected Bones", default=False, options={"SKIP_SAVE"},
        description="In Pose Mode: work on every selected bone of the active armature (one undo step)")
