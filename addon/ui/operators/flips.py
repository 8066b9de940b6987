"""qflight.fix_flips: the user's own quaternion keys made continuous (Flight tab, Graph Editor ▸ Channel)."""

import bpy

from ...blender.stack.flips import fix_flips
from ..properties import QFLIGHT_PG_bone_name
from . import operation_targets, poll_active_object, report_error

__all__ = ["QFLIGHT_OT_fix_flips", "graph_channel_menu"]


class QFLIGHT_OT_fix_flips(bpy.types.Operator):
    """Make the object's own W, X, Y, Z keys continuous by sign alone (each key the same rotation, its handles following it), so Blender's own curves stop turning the long way round"""
    bl_idname = "qflight.fix_flips"
    bl_label = "Fix Quaternion Flips"
    bl_options = {"REGISTER", "UNDO"}
    bones: bpy.props.CollectionProperty(
        type=QFLIGHT_PG_bone_name, options={"SKIP_SAVE"},
        description="Bones of the active armature to fix (a script's or the CLI's; default: Pose Mode's active bone)")
    poll = classmethod(poll_active_object)

    def execute(self, context):
        targets = operation_targets(self, context, what="the object whose quaternion keys to fix")
        if targets is None:
            return {"CANCELLED"}
        try:
            fixed = [(t, fix_flips(t)) for t in targets]
        except ValueError as exc:
            return report_error(self, exc)
        for target, frames in fixed:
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
