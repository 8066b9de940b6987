"""qflight.compose_prepared: the clip of a prepared file whose panels a farm rendered."""

import bpy

from .. import farm

__all__ = ["QFLIGHT_OT_compose_prepared"]


class QFLIGHT_OT_compose_prepared(bpy.types.Operator):
    """Compose the panel images a farm rendered from this prepared file's "QF Panel" scenes into the comparison MP4"""
    bl_idname = "qflight.compose_prepared"
    bl_label = "Compose Farm Clip"
    bl_options = {"REGISTER"}

    filepath: bpy.props.StringProperty(
        name="Output", subtype="FILE_PATH", default="//comparison.mp4",
        description="The clip to write; its panel images are read from <output>_panels beside it")
    use_prepared_range: bpy.props.BoolProperty(
        name="Prepared Range", default=True,
        description="Compose the frames the panels were prepared for")
    frame_start: bpy.props.IntProperty(name="Start", default=1,
                                       description="First frame when not the prepared range")
    frame_end: bpy.props.IntProperty(name="End", default=250,
                                     description="Last frame when not the prepared range")

    def execute(self, context):
        try:
            if self.use_prepared_range:
                out = farm.compose_prepared(self.filepath)
            else:
                out = farm.compose_prepared(self.filepath, self.frame_start, self.frame_end)
        except (ValueError, RuntimeError, OSError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Wrote {out}")
        return {"FINISHED"}
