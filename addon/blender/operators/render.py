"""qflight.render_comparison: the side-by-side clip of the comparison twins."""

import bpy

from ...render import clip
from .. import compare
from ..report import clip_labels, frame_speeds  # noqa: F401  (re-exported)

__all__ = ["QFLIGHT_OT_render_comparison", "clip_labels", "source_of", "frame_speeds"]

_ENGINES = (("BLENDER_WORKBENCH", "Workbench", "Fast, headless-friendly solid shading"),
            ("EEVEE", "EEVEE", "Blender's real-time renderer"),
            ("CYCLES", "Cycles", "Path tracing (slow)"))


def source_of(obj):
    """The flight's own object for ``obj`` (itself, or the source of a twin)."""
    name = obj.get("qflight_twin_of") if obj is not None else None
    return bpy.data.objects.get(name) if name else obj


class QFLIGHT_OT_render_comparison(bpy.types.Operator):
    """Render the comparison twins side by side into one labelled MP4 (H.264)"""
    bl_idname = "qflight.render_comparison"
    bl_label = "Render Comparison Clip"
    bl_options = {"REGISTER"}

    filepath: bpy.props.StringProperty(name="Output", subtype="FILE_PATH", default="//comparison.mp4")
    engine: bpy.props.EnumProperty(name="Engine", items=_ENGINES, default="BLENDER_WORKBENCH")
    panel_width: bpy.props.IntProperty(name="Panel Width", default=480, min=16, max=4096, step=2)
    panel_height: bpy.props.IntProperty(name="Panel Height", default=270, min=16, max=4096, step=2)
    fps: bpy.props.IntProperty(name="FPS", default=0, min=0, max=240,
                               description="Frames per second of the clip; 0: the scene's frame rate "
                                           "(fps / fps_base, e.g. 29.97)")
    frame_start: bpy.props.IntProperty(name="Start", default=0,
                                       description="First frame (any, 0 and negative included); "
                                                   "when not set: the first key pose")
    frame_end: bpy.props.IntProperty(name="End", default=0,
                                     description="Last frame (any, 0 and negative included); "
                                                 "when not set: the last key pose")
    keep_panels: bpy.props.BoolProperty(name="Keep Panel Images", default=False)
    panels: bpy.props.EnumProperty(
        name="Panels", options={"ENUM_FLAG"}, default={"EULER", "QUATERNION", "SLERP", "SQUAD"},
        items=[(k, v, f"Show the {v} twin") for k, v in compare.TWINS.items()],
        description="Which twins to show (2 to 4)")
    show_speed: bpy.props.BoolProperty(name="Live Angular Speed", default=False,
                                       description="Show each twin's angular speed under its panel, frame by frame, "
                                                   "with a speed trace and a moving cursor")

    _steps = None
    _timer = None

    @classmethod
    def poll(cls, context):
        src = source_of(context.active_object)
        if src is None or not compare.twins_of(src.name):
            cls.poll_message_set("Run Compare on the active object first")
            return False
        return True

    def _request(self, context):
        src = source_of(context.active_object)
        if src is None:
            raise ValueError("No active object: select the flight's camera")
        twins = compare.twins_of(src.name)
        frames = sorted(p.frame for p in src.qflight.keys)
        given = self.properties.is_property_set
        first = self.frame_start if given("frame_start") else (int(frames[0]) if frames else 1)
        last = self.frame_end if given("frame_end") else (int(frames[-1]) if frames else 0)
        panels = [k for k in compare.TWINS if k in self.panels]
        r = context.scene.render
        fps, fps_base = (self.fps, 1.0) if self.fps else (r.fps, r.fps_base)
        req = clip.ClipRequest(bpy.path.abspath(self.filepath), first, last, self.engine, self.panel_width,
                               self.panel_height, fps, f"{context.scene.name}: {src.name}",
                               panels=panels, keep_panels=self.keep_panels, fps_base=fps_base)
        req.validate(twins)
        if self.show_speed:
            req.speeds = frame_speeds({k: twins[k] for k in panels}, first, last)
        return src, twins, req

    def execute(self, context):
        try:
            src, twins, req = self._request(context)
        except ValueError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        session = clip.Session(context)
        wm = context.window_manager
        ok = False
        try:
            for done, total, message in clip.render_steps(context.scene, twins, clip_labels(src), req):
                if done == 0:
                    wm.progress_begin(0, total)
                wm.progress_update(done)
                if bpy.app.background:
                    print(f"qflight.render_comparison: [{done}/{total}] {message}", flush=True)
            ok = True
        except (ValueError, RuntimeError, OSError) as exc:
            self.report({"ERROR"}, f"Rendering failed: {exc}")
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
            self.report({"ERROR"}, str(exc))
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
