"""qflight.measure: angular-speed figures of the keyed rotation, re-interpolated."""

import bpy

from ... import core
from ...core.metrics import speed_figures
from ..fcurves import keyed_rotations
from . import poll_active_object

__all__ = ["QFLIGHT_OT_measure", "measure_flight"]


def measure_flight(obj, method, subframes):
    """Angular-speed figures of ``obj``'s keyed rotation re-interpolated by ``method``.

    Returns ``(figures, message)``; raises ``ValueError`` with the reason when the
    object's animation cannot be measured.
    """
    frames, quats = keyed_rotations(obj)
    if len(frames) < 2:
        raise ValueError(f"'{obj.name}' has {len(frames)} rotation key{'s' if len(frames) != 1 else ''}: "
                         "key its rotation at two or more frames first")
    times = core.sample_grid(frames, subframes)          # every key time, fractional ones too
    fig = speed_figures(core.sample(quats, frames, times, method), times)
    message = (f"{method} through {len(frames)} keys: peak {fig['peak']:.2f}°/frame at frame "
               f"{fig['peak_frame']:g}, mean {fig['mean']:.2f}°/frame, "
               f"largest velocity jump {fig['max_jump']:.3f}°/frame")
    return fig, message


class QFLIGHT_OT_measure(bpy.types.Operator):
    """Measure the angular speed of the active object's keyed rotation as Quaternion Flight would interpolate it"""
    bl_idname = "qflight.measure"
    bl_label = "Measure Flight"
    # Changes only Object.qflight.last_report, a display field: no undo step needed.
    bl_options = {"REGISTER"}

    method: bpy.props.EnumProperty(
        name="Method", items=[(m, m, "") for m in core.METHODS],
        description="Interpolation to measure (defaults to the object's Flight method)")
    samples_per_frame: bpy.props.IntProperty(
        name="Samples per Frame", default=4, min=1, max=64,
        description="More samples show shorter spikes of angular speed")

    poll = classmethod(poll_active_object)

    def invoke(self, context, event):
        self.method = context.active_object.qflight.method
        return self.execute(context)

    def execute(self, context):
        obj = context.active_object
        if obj is None:
            self.report({"ERROR"}, "No active object: select the camera to measure")
            return {"CANCELLED"}
        if not self.properties.is_property_set("method"):
            self.method = obj.qflight.method
        try:
            _, message = measure_flight(obj, self.method, self.samples_per_frame)
        except ValueError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        obj.qflight.last_report = message
        self.report({"INFO"}, message)
        return {"FINISHED"}
