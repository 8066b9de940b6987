"""qflight.render_comparison: the side-by-side clip of the comparison twins."""

import bpy

from ... import options
from ...blender.animation.twin_marks import source_of
from ...blender.compare.twins import PANELS, SMOOTHED, panel_twins
from ...blender.operations import render as render_op
from ...blender.operations.result import problem_of
from ...blender.output import clip
from ...blender.output.report_inputs import clip_labels
from . import TargetOperator, file_path_options, report_problems, report_result

__all__ = ["QFLIGHT_OT_render_comparison"]

_ENGINES = (("BLENDER_WORKBENCH", "Workbench", "Fast, headless-friendly solid shading"),
            ("EEVEE", "EEVEE", "Blender's real-time renderer"),
            ("CYCLES", "Cycles", "Path tracing (slow)"))


class QFLIGHT_OT_render_comparison(TargetOperator, bpy.types.Operator):
    """Render the comparison twins side by side into one labelled MP4 (H.264)"""
    bl_idname = "qflight.render_comparison"
    bl_label = "Render Comparison Clip"
    bl_options = {"REGISTER"}
    target_what = "the compared object"

    filepath: bpy.props.StringProperty(name="Output", subtype="FILE_PATH", default="//comparison.mp4",
                                       options=file_path_options(),
                                       description="The MP4 to write (a file, never a folder)")
    engine: bpy.props.EnumProperty(name="Engine", items=_ENGINES, default="BLENDER_WORKBENCH",
                                   description="Render engine of the panels")
    panel_width: bpy.props.IntProperty(**options.PANEL_SIZE.op_prop(
        name="Panel Width", default=480, step=2, subtype="PIXEL",
        description=f"Width of one panel; {options.PANEL_SIZE.accepted}"))
    panel_height: bpy.props.IntProperty(**options.PANEL_SIZE.op_prop(
        name="Panel Height", default=270, step=2, subtype="PIXEL",
        description=f"Height of one panel; {options.PANEL_SIZE.accepted}"))
    # Unless set, the frame rate is the scene's (FPS / Base) and the range the key poses'.
    fps: bpy.props.FloatProperty(**options.FPS.op_prop(
        name="FPS", default=24.0, precision=3,
        description=f"Frame rate of the clip (unset: the scene's); {options.FPS.accepted}"))
    frame_start: bpy.props.IntProperty(**options.FRAME.op_prop(
        name="Start", default=1, description="First frame (unset: the first key pose; negative and 0 allowed)"))
    frame_end: bpy.props.IntProperty(**options.FRAME.op_prop(
        name="End", default=250, description="Last frame (unset: the last key pose; negative and 0 allowed)"))
    keep_panels: bpy.props.BoolProperty(
        name="Keep Panel Images", default=False,
        description="Keep each panel's PNG sequence in <output>_panels (refused if it holds images already)")
    panels: bpy.props.EnumProperty(
        name="Panels", options={"ENUM_FLAG"}, default=set(PANELS),
        items=[(k, v, f"Show the {v} twin" + (" (where Compare made it: Smooth above 0)" if k == SMOOTHED else ""))
               for k, v in PANELS.items()],
        description="Which twins to show (2 to 5: Smoothed where Compare made it)")
    show_speed: bpy.props.BoolProperty(name="Live Angular Speed", default=False,
                                       description="Show each twin's angular speed under its panel, frame by frame, "
                                                   "with a speed trace and a moving cursor")

    _steps = None
    _timer = None

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is not None and (obj.type == "ARMATURE" or obj.parent_type == "BONE"):
            return True                              # the request finds the bone's comparison
        src = source_of(obj)
        if src is None or not panel_twins(src.name):
            cls.poll_message_set("Run Compare on the active object first")
            return False
        return True

    def _options(self):
        """The clip's options: a property unset means the scene's frame rate, the key poses' range."""
        is_set = self.properties.is_property_set
        return render_op.ClipOptions(
            self.filepath, self.engine, self.panel_width, self.panel_height, self.fps if is_set("fps") else None,
            self.frame_start if is_set("frame_start") else None,
            self.frame_end if is_set("frame_end") else None, self.keep_panels, tuple(self.panels), self.show_speed)

    def execute(self, context):
        targets = self.targets(context, compared=True)
        if targets is None:
            return {"CANCELLED"}
        wm = context.window_manager

        def progress(done, total, message):
            if done == 0:
                wm.progress_begin(0, total)
            wm.progress_update(done)
        try:
            result = render_op.op(targets, self._options(), progress, context)
        finally:
            wm.progress_end()
        cancelled = report_result(self, result)
        if cancelled:
            return cancelled
        self.report({"INFO"}, f"Wrote {result.output}")
        return {"FINISHED"}

    # Interactive: one step per timer tick, Esc cancels (headless callers use execute).
    def invoke(self, context, event):
        targets = self.targets(context, compared=True)
        if targets is None:
            return {"CANCELLED"}
        src = targets[0]
        try:
            twins, req = render_op.prepare(src, self._options(), context.scene)
        except ValueError as exc:
            report_problems(self, [problem_of(exc)])
            return {"CANCELLED"}
        self._req, self._session = req, clip.Session(context)
        self._steps = clip.render_steps(context.scene, twins, clip_labels(src), req)
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.01, window=context.window)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _finish(self, context, ok):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        self._steps.close()
        self._session.restore(self._req, ok)

    def modal(self, context, event):
        if event.type == "ESC":
            self._finish(context, False)
            self.report({"WARNING"}, "Comparison render cancelled; nothing was written")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        try:
            done, total, message = next(self._steps)
            context.window_manager.progress_update(done)
            context.workspace.status_text_set(f"Quaternion Flight: {message} (Esc to cancel)")
        except StopIteration:
            context.workspace.status_text_set(None)
            self._finish(context, True)
            self.report({"INFO"}, f"Wrote {self._req.output}")
            return {"FINISHED"}
        except (ValueError, RuntimeError, OSError) as exc:
            context.workspace.status_text_set(None)
            self._finish(context, False)
            self.report({"ERROR"}, f"Rendering failed: {exc}")
            return {"CANCELLED"}
        return {"RUNNING_MODAL"}
