"""qflight.live: turn Live on or off for the active object (docs/live.md)."""

import bpy

from ...blender.operations import live as live_op
from .. import live_handlers
from . import TargetOperator, poll_active_object, report_result

__all__ = ["QFLIGHT_OT_live"]


class QFLIGHT_OT_live(TargetOperator, bpy.types.Operator):
    """Live: key as usual in your own action and the flight follows (re-baked shortly after each edit); press again to turn it off (the flight stays as last baked)"""
    bl_idname = "qflight.live"
    bl_label = "Live"
    bl_options = {"REGISTER", "UNDO"}
    target_what = "the object to fly live"
    poll = classmethod(poll_active_object)

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        on = not all(t.settings.live for t in targets)
        result = live_op.op(targets, on=on)
        live_handlers.sync()                     # the depsgraph handler only while the file has live targets
        cancelled = report_result(self, result)
        if cancelled:
            return cancelled
        names = ", ".join(repr(t.name) for t in result.targets)
        self.report({"INFO"}, f"Live on for {names}: key as usual, the flight follows" if on
                    else f"Live off for {names}: the flight stays as last baked")
        return {"FINISHED"}
