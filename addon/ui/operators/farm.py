"""qflight.compose_prepared: the clip of a prepared file whose panels a farm rendered."""

import bpy

from ... import files, options
from ...blender.output import farm
from ...blender.operations.result import problem_of
from . import file_path_options, report_problems

__all__ = ["QFLIGHT_OT_compose_prepared"]


class QFLIGHT_OT_compose_prepared(bpy.types.Operator):
    """Compose the panel images a farm rendered from this prepared file's "QF Panel" scenes into the comparison MP4"""
    bl_idname = "qflight.compose_prepared"
    bl_label = "Compose Farm Clip"
    bl_options = {"REGISTER"}

    filepath: bpy.props.StringProperty(
        name="Output", subtype="FILE_PATH", default="//comparison.mp4", options=file_path_options(),
        description="The clip to write; its panel images are read from <output>_panels beside it")
    # Unless set, the frame range is the one the panels were prepared for.
    frame_start: bpy.props.IntProperty(**options.FRAME.op_prop(
        name="Start", default=1, description="First frame (unset: the prepared range's first)"))
    frame_end: bpy.props.IntProperty(**options.FRAME.op_prop(
        name="End", default=250, description="Last frame (unset: the prepared range's last)"))
    show_speed: bpy.props.BoolProperty(
        name="Show Speed", default=False,
        description="Print the live angular speed under each panel (unset: as the file was prepared)")

    def execute(self, context):
        try:
            given = self.properties.is_property_set
            path = files.check_output(files.blend_relative(self.filepath, bpy.data.filepath, "Output"), "Output",
                                      (".mp4",))
            out = farm.compose_prepared(path, self.frame_start if given("frame_start") else None,
                                        self.frame_end if given("frame_end") else None,
                                        self.show_speed if given("show_speed") else None)
        except (ValueError, RuntimeError, OSError) as exc:
            report_problems(self, [problem_of(exc)])
            return {"CANCELLED"}
        self.report({"INFO"}, f"Wrote {out}")
        return {"FINISHED"}
