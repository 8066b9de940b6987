"""qflight.measure: angular-speed figures of the keyed rotation, re-interpolated."""

import bpy
import numpy as np

from ... import core, options
from ...core.metrics import speed_figures
from ..fcurves import keyed_rotations
from . import poll_active_object

__all__ = ["QFLIGHT_OT_measure", "measure_flight"]


def measure_flight(obj, method, subframes):
    """Angular-speed figures of ``obj``'s keyed rotation re-interpolated by ``method``.

    Sampled on ``core.sample_grid(key frames, subframes)``; the speed jump at each
    interior key is the difference of the curve's analytic one-sided angular
    velocities there (``core.angular_velocity``, sides 'left' and 'right').
    Returns ``(figures, message)``; raises ``ValueError`` with the reason when the
    object's animation cannot be measured.
    """
    frames, quats = keyed_rotations(obj)
    if len(frames) < 2:
        raise ValueError(f"'{obj.name}' has {len(frames)} rotation key{'s' if len(frames) != 1 else ''}: "
                         "key its rotation at two or more frames first")
    times = core.sample_grid(frames, subframes)
    fig = speed_figures(core.sample(quats, frames, times, method), times)
    inner = frames[1:-1]
    left, right = (core.angular_velocity(quats, frames, inner, method, side=side) for side in ("left", "right"))
    fig["max_key_jump"] = float(np.degrees(np.linalg.norm(right - left, axis=-1)).max()) if len(inner) else 0.0
    message = (f"{method} through {len(frames)} keys: peak {fig['peak']:.2f}°/frame at frame "
               f"{fig['peak_frame']:g}, mean {fig['mean']:.2f}°/frame, "
               f"largest speed jump at a key {fig['max_key_jump']:.3f}°/frame")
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
    samples_per_frame: bpy.props.IntProperty(**options.MEASURE_SAMPLES.op_prop(
        name="Samples per Frame", default=4,
        description=f"More samples show shorter spikes of angular speed; {options.MEASURE_SAMPLES.accepted}"))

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
            n = options.MEASURE_SAMPLES.check(self.samples_per_frame)
            _, message = measure_flight(obj, self.method, n)
        except ValueError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        obj.qflight.last_report = message
        self.report({"INFO"}, message)
        return {"FINISHED"}
