"""qflight.measure: angular-speed figures of the keyed rotation, re-interpolated."""

import bpy

from ... import core, options
from ...blender.operations import speed as speed_op
from . import TargetOperator, poll_active_object, report_result

__all__ = ["QFLIGHT_OT_measure"]


class QFLIGHT_OT_measure(TargetOperator, bpy.types.Operator):
    """Measure the angular speed of the active object's keyed rotation as Quaternion Flight would interpolate it"""
    bl_idname = "qflight.measure"
    bl_label = "Measure Flight"
    # Changes only Object.qflight.last_report, a display field: no undo step needed.
    bl_options = {"REGISTER"}
    target_what = "the camera to measure"

    method: bpy.props.EnumProperty(
        name="Method", items=[(m, m, "") for m in core.METHODS],
        description="Interpolation to measure (defaults to the object's Flight method)")
    samples_per_frame: bpy.props.IntProperty(**options.MEASURE_SAMPLES.op_prop(
        name="Samples per Frame", default=4,
        description=f"More samples show shorter spikes of angular speed; {options.MEASURE_SAMPLES.accepted}"))
    poll = classmethod(poll_active_object)

    def invoke(self, context, event):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        self.method = targets[0].settings.method
        return self.execute(context)

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        if not self.properties.is_property_set("method"):
            self.method = targets[0].settings.method
        result = speed_op.op(targets, speed_op.SpeedOptions(self.method, self.samples_per_frame))
        cancelled = report_result(self, result)
        if cancelled:
            return cancelled
        self.report({"INFO"}, result.message)
        return {"FINISHED"}
