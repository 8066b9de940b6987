"""qflight.fix_flips: the user's own quaternion keys made continuous (Flight tab, Graph Editor ▸ Channel)."""

import bpy

from ...blender.stack.flips import fix_flips
from . import active_target, poll_active_object, report_error

__all__ = ["QFLIGHT_OT_fix_flips", "graph_channel_menu"]


class QFLIGHT_OT_fix_flips(bpy.types.Operator):
    """Make the object's own W, X, Y, Z keys continuous by sign alone (each key the same rotation, its handles following it), so Blender's own curves stop turning the long way round"""
    bl_idname = "qflight.fix_flips"
    bl_label = "Fix Quaternion Flips"
    bl_options = {"REGISTER", "UNDO"}
    poll = classmethod(poll_active_object)

    def execute(self, context):
        target = active_target(self, context, "the object whose quaternion keys to fix")
        if target is None:
            return {"CANCELLED"}
        try:
            frames = fix_flips(target)
        except ValueError as exc:
            return report_error(self, exc)
        if frames:
            shown = ", ".join(f"{f:g}" for f in frames[:12]) + (", …" if len(frames) > 12 else "")
            self.report({"INFO"}, f"Fixed the quaternion flips of '{target.name}': negated the "
                                  f"key{'s' if len(frames) != 1 else ''} at frame{'s' if len(frames) != 1 else ''} {shown}")
        else:
            self.report({"INFO"}, f"'{target.name}' has no quaternion flips: its keys were already continuous")
        return {"FINISHED"}


def graph_channel_menu(self, context):
    """Graph Editor ▸ Channel: Fix Quaternion Flips."""
    self.layout.separator()
    self.layout.operator(QFLIGHT_OT_fix_flips.bl_idname, icon="ORIENTATION_GIMBAL")
