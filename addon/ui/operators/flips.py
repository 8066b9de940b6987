"""qflight.fix_flips: the user's own quaternion keys made continuous (Flight tab, Graph Editor ▸ Channel)."""

import bpy

from ...blender.operations import flips as flips_op
from . import TargetOperator, poll_active_object, report_result

__all__ = ["QFLIGHT_OT_fix_flips", "graph_channel_menu"]


class QFLIGHT_OT_fix_flips(TargetOperator, bpy.types.Operator):
    """Make the object's own W, X, Y, Z keys continuous by sign alone (each key the same rotation, its handles following it), so Blender's own curves stop turning the long way round"""
    bl_idname = "qflight.fix_flips"
    bl_label = "Fix Quaternion Flips"
    bl_options = {"REGISTER", "UNDO"}
    target_what = "the object whose quaternion keys to fix"
    poll = classmethod(poll_active_object)

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        result = flips_op.op(targets)
        cancelled = report_result(self, result)
        if cancelled:
            return cancelled
        for target, frames in zip(result.targets, result.frames):
            what = f"'{target.name}'" + (f" bone '{target.bone_name}'" if target.kind == "BONE" else "")
            if frames:
                shown = ", ".join(f"{f:g}" for f in frames[:12]) + (", …" if len(frames) > 12 else "")
                many = "s" if len(frames) != 1 else ""
                self.report({"INFO"}, f"Fixed the quaternion flips of {what}: negated the key{many} at "
                                      f"frame{many} {shown}")
            else:
                self.report({"INFO"}, f"{what} has no quaternion flips: its keys were already continuous")
        return {"FINISHED"}


def graph_channel_menu(self, context):
    """Graph Editor ▸ Channel: Fix Quaternion Flips."""
    self.layout.separator()
    self.layout.operator(QFLIGHT_OT_fix_flips.bl_idname, icon="ORIENTATION_GIMBAL")
