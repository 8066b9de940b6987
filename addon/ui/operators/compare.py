"""qflight.compare and qflight.export_metrics."""

import bpy
from bpy_extras.io_utils import ExportHelper

from ... import core
from ...blender.animation.twin_marks import remove_comparison, source_name, twins_in
from ...blender.operations import compare as compare_op, metrics as metrics_op
from . import TargetOperator, file_path_options, poll_active_object, report_result
from ..properties import compare_setting

__all__ = ["QFLIGHT_OT_compare", "QFLIGHT_OT_export_metrics", "QFLIGHT_OT_remove_comparison"]

_ORDER_ITEMS = [(o, o, f"Euler order {o}") for o in core.ORDERS]


class QFLIGHT_OT_compare(TargetOperator, bpy.types.Operator):
    """Build twin cameras that differ only in rotation interpolation (Blender Euler, Blender quaternion, SLERP, SQUAD) and measure them"""
    bl_idname = "qflight.compare"
    bl_label = "Compare"
    bl_options = {"REGISTER", "UNDO"}
    target_what = "the object to compare"

    euler_order: compare_setting("euler_order", operator=True)
    subframes: compare_setting("subframes", operator=True)
    margin_deg: compare_setting("margin_deg", operator=True)
    euler_filter: compare_setting("euler_filter", operator=True)

    poll = classmethod(poll_active_object)

    def invoke(self, context, event):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        s, owner = targets[0].settings, targets[0].owner
        mode = s.original_rotation_mode if s.is_baked else owner.rotation_mode
        if mode in core.ORDERS:
            self.euler_order = mode
        return self.execute(context)

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        result = compare_op.op(targets, overrides=dict(
            euler_order=self.euler_order, subframes=self.subframes, margin_deg=self.margin_deg,
            euler_filter=self.euler_filter))
        cancelled = report_result(self, result)
        if cancelled:
            return cancelled
        for line in compare_op.verdicts(result.document):
            self.report({"INFO"}, line)
        return {"FINISHED"}


class QFLIGHT_OT_remove_comparison(TargetOperator, bpy.types.Operator):
    """Remove the comparison twins (all of them, or the active object's) and the actions made for them"""
    bl_idname = "qflight.remove_comparison"
    bl_label = "Remove Comparison"
    bl_options = {"REGISTER", "UNDO"}
    target_what = "the object whose twins to remove"

    only_active: bpy.props.BoolProperty(
        name="Only the Active Object's", default=False,
        description="Remove only the twins of the active object, not every comparison")

    def execute(self, context):
        obj = context.active_object
        if self.only_active and obj is None:
            self.report({"ERROR"}, "No active object: select the object whose twins to remove")
            return {"CANCELLED"}
        name = None
        if self.only_active:                     # a twin's source, else the active object's (or bone's) own
            name = source_name(obj)
            if name is None:
                targets = self.targets(context)
                if targets is None:
                    return {"CANCELLED"}
                name = targets[0].name
        n = len(twins_in(name))
        remove_comparison(name)
        self.report({"INFO"}, f"Removed {n} comparison twin{'s' if n != 1 else ''}")
        return {"FINISHED"}


class QFLIGHT_OT_export_metrics(TargetOperator, bpy.types.Operator, ExportHelper):
    """Write the comparison metrics as JSON and CSV, with PNG plots of angular speed and view direction"""
    bl_idname = "qflight.export_metrics"
    bl_label = "Export Metrics"
    bl_options = {"REGISTER"}

    # ExportHelper: the file browser with a *.json filter and Blender's overwrite warning;
    # headless callers pass filepath= with EXEC_DEFAULT. NAME.csv and NAME_*.png go beside it.
    filename_ext = ".json"
    filepath: bpy.props.StringProperty(
        name="File Path", maxlen=1024, subtype="FILE_PATH", options=file_path_options(),
        description="The .json file to write (NAME.csv and NAME_*.png go beside it), or a folder for metrics.*")
    filter_glob: bpy.props.StringProperty(default="*.json", options={"HIDDEN"}, maxlen=255)
    plots: bpy.props.BoolProperty(name="Plots", default=True, description="Also write the PNG plots")
    target_what = "the compared object"

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None:
            cls.poll_message_set("Run Compare on the active object first")
            return False
        if obj.type == "ARMATURE" or obj.parent_type == "BONE":
            return True                          # execute finds the bone's comparison
        if not obj.qflight.comparison:
            cls.poll_message_set("Run Compare on the active object first")
            return False
        return True

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        result = metrics_op.op(targets, metrics_op.MetricsOptions(self.filepath, self.plots))
        cancelled = report_result(self, result)
        if cancelled:
            return cancelled
        self.report({"INFO"}, "Wrote " + ", ".join(result.paths))
        return {"FINISHED"}
