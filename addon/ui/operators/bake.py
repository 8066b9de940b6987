"""qflight.bake and qflight.restore_keys."""

import bpy

from ...blender.bake import bake, flight_action
from ...operation_options import BakeOptions
from ...progress import Progress
from . import active_target, poll_active_object, report_error, report_problems
from ..properties import BAKE_SETTINGS, bake_setting

__all__ = ["QFLIGHT_OT_bake", "QFLIGHT_OT_restore_keys"]

_SETTINGS = tuple(BAKE_SETTINGS)
assert set(_SETTINGS) == set(BakeOptions.names()), "bake settings out of step with BakeOptions"


class QFLIGHT_OT_bake(bpy.types.Operator):
    """Bake the key poses into ordinary keyframes with Quaternion Flight's SLERP or SQUAD (the original animation is kept)"""
    bl_idname = "qflight.bake"
    bl_label = "Bake Flight"
    bl_options = {"REGISTER", "UNDO"}

    # Numeric limits are soft here: execute refuses a script's out-of-range value.
    method: bake_setting("method", operator=True)
    clamp: bake_setting("clamp", operator=True)
    timing: bake_setting("timing", operator=True)
    tolerance_deg: bake_setting("tolerance_deg", operator=True)
    subframes: bake_setting("subframes", operator=True)
    location_interpolation: bake_setting("location_interpolation", operator=True)
    ease_in: bake_setting("ease_in", operator=True)
    ease_out: bake_setting("ease_out", operator=True)
    location_tolerance: bake_setting("location_tolerance", operator=True)
    smooth_deg: bake_setting("smooth_deg", operator=True)

    poll = classmethod(poll_active_object)

    def invoke(self, context, event):
        settings = context.active_object.qflight
        for name in _SETTINGS:
            setattr(self, name, getattr(settings, name))
        return self.execute(context)

    def execute(self, context):
        target = active_target(self, context)
        if target is None:
            return {"CANCELLED"}
        settings = target.settings
        values = {n: getattr(self, n) if self.properties.is_property_set(n) else getattr(settings, n)
                  for n in _SETTINGS}
        try:
            request = BakeOptions(**values)
        except ValueError as exc:
            return report_error(self, exc)
        wm = context.window_manager
        wm.progress_begin(0, bake.STEPS)
        steps = iter(range(1, bake.STEPS + 1))
        shown = Progress(bake.STEPS) if bpy.app.background else None     # the bar is a no-op headless

        def progress(message):
            wm.progress_update(next(steps, bake.STEPS))
            if shown is not None:
                shown.step(message)
        try:
            result = bake.bake(target, request, progress)
        except ValueError as exc:
            return report_error(self, exc)
        finally:
            wm.progress_end()
        settings.last_keys, settings.last_samples = result.rotation_keys, result.samples
        settings.last_error_deg, settings.last_time_ms = result.max_error_deg, result.seconds * 1e3
        smoothing = result.smoothing
        settings.last_jitter_before = smoothing.jitter_before if smoothing else 0.0
        settings.last_jitter_after = smoothing.jitter_after if smoothing else 0.0
        report_problems(self, result.warnings)
        if smoothing:
            self.report({"INFO"}, f"Baked a smoothed recording into '{settings.flight_action.name}': "
                                  f"{smoothing.sentence(request.smooth_deg)} (measured on the written curves), "
                                  f"{result.location_keys} location keys, {result.seconds * 1e3:.0f} ms")
            return {"FINISHED"}
        self.report({"INFO"}, f"Baked {request.method} into '{settings.flight_action.name}': "
                              f"{result.rotation_keys} rotation and {result.location_keys} location keys "
                              f"for {result.samples} samples, max error {result.max_error_deg:.4f}° "
                              f"(measured on the written curves), {result.seconds * 1e3:.0f} ms")
        return {"FINISHED"}


class QFLIGHT_OT_restore_keys(bpy.types.Operator):
    """Put back the animation the bake replaced, exactly as it was"""
    bl_idname = "qflight.restore_keys"
    bl_label = "Restore Original"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None or not obj.qflight.is_baked:
            cls.poll_message_set("The active object has no bake to restore")
            return False
        return True

    def execute(self, context):
        target = active_target(self, context)
        if target is None:
            return {"CANCELLED"}
        try:
            flight_action.restore(target)
        except ValueError as exc:
            return report_error(self, exc)
        self.report({"INFO"}, f"Restored the original animation of '{target.name}'")
        return {"FINISHED"}

