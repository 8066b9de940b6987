"""qflight.measure: angular-speed figures of the keyed rotation, re-interpolated."""

import bpy

from ... import core, options
from ...blender.compare.flight_speed import measure_flight
from . import operation_targets, poll_active_object, report_error
from ..properties import QFLIGHT_PG_bone_name

__all__ = ["QFLIGHT_OT_measure"]


class QFLIGHT_OT_measure(bpy.types.Operator):
    """Measure the angular speed of the active object's keyed rotation as Quaternion Flight would interpolate it"""
    bl_idname = "qflight.measure"
    bl_label = "Measure Flight"
    # Changes only Object.qflight.last_report, a display field: no undo step needed.
    bl_options = {"REGISTER"}

    method: bpy.props.EnumProperty(
        name="Method", items=[(m, m, "") for m in core.METHODS],
        description="Interpolation to measure (defaults to the object's Flight method)")
    samples_per_frame: bpy.props.IntProperty(**options.MEASURE_SAMPLES.op_prop(
        name="Samples per Frame", default=4,
        description=f"More samples show shorter spikes of angular speed; {options.MEASURE_SAMPLES.accepted}"))

    bones: bpy.props.CollectionProperty(type=QFLIGHT_PG_bone_name, options={"SKIP_SAVE"},
                                        description="The bone of the active armature to measure (one)")
    poll = classmethod(poll_active_object)

    def invoke(self, context, event):
        targets = operation_targets(self, context, what="the camera to measure")
        if targets is None:
            return {"CANCELLED"}
        self.method = targets[0].settings.method
        return self.execute(context)

    def execute(self, context):
        targets = operation_targets(self, context, what="the camera to measure")
        if targets is None:
            return {"CANCELLED"}
        target = targets[0]
        if not self.properties.is_property_set("method"):
            self.method = target.settings.method
        try:
            n = options.MEASURE_SAMPLES.check(self.samples_per_frame)
            _, message = measure_flight(target, self.method, n)
        except ValueError as exc:
            return report_error(self, exc)
        target.settings.last_report = message
        self.report({"INFO"}, message)
        return {"FINISHED"}
