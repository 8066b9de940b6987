"""qflight.render_comparison: the side-by-side clip of the comparison twins."""

import bpy

from ... import options
from ...progress import Progress
from ...blender.animation.target import Target
from ...blender.animation.twin_marks import source_of
from ...blender.compare.twins import PANELS, SMOOTHED, panel_twins
from ...blender.output import clip
from ...blender.output.clip import clip_request
from ...blender.output.report_inputs import clip_labels, clip_speeds
from . import bone_names, file_path_options, operation_targets, report_error
from ..properties import QFLIGHT_PG_bone_name

__all__ = ["QFLIGHT_OT_render_comparison"]

_ENGINES = (("BLENDER_WORKBENCH", "Workbench", "Fast, headless-friendly solid shading"),
            ("EEVEE", "EEVEE", "Blender's real-time renderer"),
            ("CYCLES", "Cycles", "Path tracing (slow)"))


class QFLIGHT_OT_render_comparison(bpy.types.Operator):
    """Render the comparison twins side by side into one labelled MP4 (H.264)"""
    bl_idname = "qflight.render_comparison"
    bl_label = "Render Comparison Clip"
    bl_options = {"REGISTER"}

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

    bones: bpy.props.CollectionProperty(type=QFLIGHT_PG_bone_name, options={"SKIP_SAVE"},
                                        description="The compared bone of the active armature (one)")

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

    def _source(self, context):
        """The compared target: the active object's (or a twin's source), or a bone's."""
        obj = context.active_object
        src = source_of(obj)
        if src is None:
            raise ValueError("No active object: select the flight's camera")
        if src is obj and (obj.type == "ARMATURE" or obj.parent_type == "BONE" or bone_names(self)):
            targets = operation_targets(self, context, what="the compared object")
            if targets is None:
                raise ValueError("no bone to render: select the compared bone")
            return targets[0]
        return Target(src)

    def _request(self, context):
        src = self._source(context)
        twins = panel_twins(src.name)
        if not twins:
            raise ValueError(f"'{src.name}' has no comparison twins: run Compare first")
        is_set = self.properties.is_property_set
        first, last = self.frame_start, self.frame_end
        if not (is_set("frame_start") and is_set("frame_end")):
            frames = sorted(p.frame for p in src.settings.keys)
            if not frames:
                raise ValueError(f"'{src.name}' has no key poses: capture them, or give a frame range")
            first = first if is_set("frame_start") else int(frames[0])
            last = last if is_set("frame_end") else int(frames[-1])
        sc = context.scene
        fps = self.fps if is_set("fps") else None
        # Smoothed is a panel where Compare made its twin (Smooth above 0), and only there
        panels = [k for k in PANELS if k in self.panels and (k in twins or k != SMOOTHED)]
        req = clip_request(self.filepath, first, last, self.engine, self.panel_width, self.panel_height, fps,
                           f"{sc.name}: {src.name}", panels, self.keep_panels, sc)
        req.validate(twins)
        if self.show_speed:
            req.speeds, req.key_frames = clip_speeds({k: twins[k] for k in panels}, first, last, src)
        return src, twins, req

    def execute(self, context):
        try:
            src, twins, req = self._request(context)
        except ValueError as exc:
            return report_error(self, exc)
        session = clip.Session(context)
        wm = context.window_manager
        ok = False
        # headless, the window manager's progress prints nothing: our own line (one updating line on a terminal)
        shown = Progress(weights=clip.step_frames(req, twins)) if bpy.app.background else None
        try:
            for done, total, message in clip.render_steps(context.scene, twins, clip_labels(src), req):
                if done == 0:
                    wm.progress_begin(0, total)
                wm.progress_update(done)
                if shown is not None:
                    shown(done, total, message)
            ok = True
        except (ValueError, RuntimeError, OSError) as exc:
            self.report({"ERROR"}, f"Rendering failed: {exc}")
            return {"CANCELLED"}
        except KeyboardInterrupt:                     # Ctrl-C in a terminal: as Esc in the UI
            self.report({"ERROR"}, "Comparison render interrupted; no output was replaced")
            return {"CANCELLED"}
        finally:
            wm.progress_end()
            session.restore(req, ok)
        self.report({"INFO"}, f"Wrote {req.output}")
        return {"FINISHED"}

    # Interactive: one step per timer tick, Esc cancels (headless callers use execute).
    def invoke(self, context, event):
        try:
            src, twins, req = self._request(context)
        except ValueError as exc:
            return report_error(self, exc)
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
