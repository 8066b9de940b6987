"""qflight.bake and qflight.restore_keys."""

import bpy

from ...blender.operations import bake as bake_op, restore as restore_op
from ...operation_options import BakeOptions
from . import SelectedBonesOperator, poll_active_object, report_result
from ..properties import BAKE_SETTINGS, bake_setting

__all__ = ["QFLIGHT_OT_bake", "QFLIGHT_OT_restore_keys"]

_SETTINGS = tuple(BAKE_SETTINGS)
assert set(_SETTINGS) == set(BakeOptions.names()), "bake settings out of step with BakeOptions"


class QFLIGHT_OT_bake(SelectedBonesOperator, bpy.types.Operator):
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
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        for name in _SETTINGS:
            setattr(self, name, getattr(targets[0].settings, name))
        return self.execute(context)

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        overrides = {n: getattr(self, n) for n in _SETTINGS if self.properties.is_property_set(n)}
        wm = context.window_manager
        total = bake_op.steps(targets)
        wm.progress_begin(0, total)
        done = iter(range(1, total + 1))
        try:
            result = bake_op.op(targets, overrides=overrides, progress=lambda _: wm.progress_update(next(done, total)))
        finally:
            wm.progress_end()
        cancelled = report_result(self, result)
        if cancelled:
            return cancelled
        for target, request, baked in zip(result.targets, result.requests, result.results):
            self._said(target, request, baked)
        return {"FINISHED"}

    def _said(self, target, request, result):
        what = f" '{target.bone_name}'" if target.kind == "BONE" else ""
        action = target.settings.flight_action.name
        if result.smoothing:
            self.report({"INFO"}, f"Baked a smoothed recording{what} into '{action}': "
                                  f"{result.smoothing.sentence(request.smooth_deg)} (measured on the written curves), "
                                  f"{result.location_keys} location keys, {result.seconds * 1e3:.0f} ms")
            return
        self.report({"INFO"}, f"Baked {request.method}{what} into '{action}': "
                              f"{result.rotation_keys} rotation and {result.location_keys} location keys "
                              f"for {result.samples} samples, max error {result.max_error_deg:.4f}° "
                              f"(measured on the written curves), {result.seconds * 1e3:.0f} ms")


class QFLIGHT_OT_restore_keys(SelectedBonesOperator, bpy.types.Operator):
    """Put back the animation the bake replaced, exactly as it was"""
    bl_idname = "qflight.restore_keys"
    bl_label = "Restore Original"
    bl_options = {"REGISTER", "UNDO"}
    target_what = "the object to restore"

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None:
            cls.poll_message_set("No active object")
            return False
        if (obj.type == "ARMATURE" and obj.mode == "POSE") or obj.parent_type == "BONE":
            return True                       # execute names the bone when it has no bake
        if obj.type == "ARMATURE" and obj.pose is not None and any(pb.qflight.is_baked for pb in obj.pose.bones):
            return True                       # a script's bones=[...] in Object Mode, as Capture and Bake take
        if not obj.qflight.is_baked:
            cls.poll_message_set("The active object has no bake to restore")
            return False
        return True

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        result = restore_op.op(targets, restore_op.RestoreOptions(only_baked=self.selected_bones))
        cancelled = report_result(self, result)
        if cancelled:
            return cancelled
        self.report({"INFO"}, f"Restored the original animation of {', '.join(repr(t.name) for t in result.targets)}")
        return {"FINISHED"}
