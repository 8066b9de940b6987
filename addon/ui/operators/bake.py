"""qflight.bake and qflight.restore_keys."""

import bpy

from ...blender.bake import bake, batch, flight_action
from ...operation_options import BakeOptions
from ...progress import Progress
from . import operation_targets, poll_active_object, report_error, report_problems
from ..properties import BAKE_SETTINGS, QFLIGHT_PG_bone_name, bake_setting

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
    selected_bones: bpy.props.BoolProperty(
        name="Selected Bones", default=False, options={"SKIP_SAVE"},
        description="In Pose Mode: bake every selected bone of the active armature (one undo step)")
    bones: bpy.props.CollectionProperty(
        type=QFLIGHT_PG_bone_name, options={"SKIP_SAVE"},
        description="Bones of the active armature to bake (a script's or the CLI's; default: Pose Mode's)")

    poll = classmethod(poll_active_object)

    def invoke(self, context, event):
        targets = operation_targets(self, context, self.selected_bones)
        if targets is None:
            return {"CANCELLED"}
        for name in _SETTINGS:
            setattr(self, name, getattr(targets[0].settings, name))
        return self.execute(context)

    def execute(self, context):
        targets = operation_targets(self, context, self.selected_bones)
        if targets is None:
            return {"CANCELLED"}
        try:
            jobs = [(t, BakeOptions(**{n: getattr(self, n) if self.properties.is_property_set(n)
                                       else getattr(t.settings, n) for n in _SETTINGS})) for t in targets]
        except ValueError as exc:
            return report_error(self, exc)
        wm = context.window_manager
        total = bake.STEPS * len(jobs)
        wm.progress_begin(0, total)
        steps = iter(range(1, total + 1))
        shown = Progress(total) if bpy.app.background else None     # the bar is a no-op headless

        def progress(message):
            wm.progress_update(next(steps, total))
            if shown is not None:
                shown.step(message)
        try:
            results = batch.bake_all(jobs, progress)
        except ValueError as exc:
            return report_error(self, exc)
        finally:
            wm.progress_end()
        for (target, request), result in zip(jobs, results):
            self._said(target, request, result, len(jobs) > 1)
        return {"FINISHED"}

    def _said(self, target, request, result, many=False):
        """Store a target's bake figures for the Flight tab and report them (``many``: one of
        several targets, so its warnings name it)."""
        settings = target.settings
        settings.last_keys, settings.last_samples = result.rotation_keys, result.samples
        settings.last_error_deg, settings.last_time_ms = result.max_error_deg, result.seconds * 1e3
        smoothing = result.smoothing
        settings.last_jitter_before = smoothing.jitter_before if smoothing else 0.0
        settings.last_jitter_after = smoothing.jitter_after if smoothing else 0.0
        report_problems(self, [f"'{target.name}': {w}" for w in result.warnings] if many else result.warnings)
        what = f" '{target.bone_name}'" if target.kind == "BONE" else ""
        if smoothing:
            self.report({"INFO"}, f"Baked a smoothed recording{what} into '{settings.flight_action.name}': "
                                  f"{smoothing.sentence(request.smooth_deg)} (measured on the written curves), "
                                  f"{result.location_keys} location keys, {result.seconds * 1e3:.0f} ms")
            return
        self.report({"INFO"}, f"Baked {request.method}{what} into '{settings.flight_action.name}': "
                              f"{result.rotation_keys} rotation and {result.location_keys} location keys "
                              f"for {result.samples} samples, max error {result.max_error_deg:.4f}° "
                              f"(measured on the written curves), {result.seconds * 1e3:.0f} ms")


class QFLIGHT_OT_restore_keys(bpy.types.Operator):
    """Put back the animation the bake replaced, exactly as it was"""
    bl_idname = "qflight.restore_keys"
    bl_label = "Restore Original"
    bl_options = {"REGISTER", "UNDO"}

    selected_bones: bpy.props.BoolProperty(
        name="Selected Bones", default=False, options={"SKIP_SAVE"},
        description="In Pose Mode: restore every selected baked bone of the active armature")
    bones: bpy.props.CollectionProperty(type=QFLIGHT_PG_bone_name, options={"SKIP_SAVE"},
                                        description="Bones of the active armature to restore")

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None:
            cls.poll_message_set("No active object")
            return False
        if (obj.type == "ARMATURE" and obj.mode == "POSE") or obj.parent_type == "BONE":
            return True                       # execute names the bone when it has no bake
        if not obj.qflight.is_baked:
            cls.poll_message_set("The active object has no bake to restore")
            return False
        return True

    def execute(self, context):
        targets = operation_targets(self, context, self.selected_bones, "the object to restore")
        if targets is None:
            return {"CANCELLED"}
        if self.selected_bones and len(targets) > 1:
            targets = [t for t in targets if t.settings.is_baked] or targets
        try:
            for target in targets:
                if not target.settings.is_baked:
                    raise ValueError(f"'{target.name}' has no bake to restore")
            for target in targets:
                flight_action.restore(target)
        except ValueError as exc:
            return report_error(self, exc)
        self.report({"INFO"}, f"Restored the original animation of {', '.join(repr(t.name) for t in targets)}")
        return {"FINISHED"}

