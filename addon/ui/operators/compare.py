"""qflight.compare and qflight.export_metrics."""

import json

import bpy
import numpy as np
from bpy_extras.io_utils import ExportHelper

from ... import core, files, options
from ...blender.animation.twin_marks import is_twin, remove_comparison, source_name, twins_in
from ...blender.compare import build, measure, smoothing, twins as twin_lib
from ...blender.output import metrics_files
from ...blender.poses.key_list import flight_turns_deg, key_poses_with_turns
from ...operation_options import CompareOptions
from . import file_path_options, operation_targets, poll_active_object, report_error, report_problems
from ..properties import QFLIGHT_PG_bone_name

__all__ = ["QFLIGHT_OT_compare", "QFLIGHT_OT_export_metrics", "QFLIGHT_OT_remove_comparison"]

_ORDER_ITEMS = [(o, o, f"Euler order {o}") for o in core.ORDERS]


def _run_comparison(target, request):
    twins = build.build_twins(target, request)
    frames = [p.frame for p in sorted(target.settings.keys, key=lambda p: p.frame)]
    _, _, quats, turns, _ = key_poses_with_turns(target)
    # how far the flight (and the user's animation) turns on each segment, full turns included
    turns_deg = flight_turns_deg(quats, np.concatenate([np.zeros((1, 3)), turns]))[1:].tolist()
    metrics, _, _, _ = measure.measure_twins(twins, frames, request, turns_deg)
    doc = metrics_files.comparison_document(target.name, request, frames, quats, metrics)
    doc["key_turns_deg"] = turns_deg
    if target.settings.smooth_deg > 0 and len(frames) >= 3:    # the smoothed flight against the recording
        doc["smoothing"] = smoothing.compare_smoothing(target, twins["SLERP"], request)
    target.settings.comparison = json.dumps(doc)
    return doc


class QFLIGHT_OT_compare(bpy.types.Operator):
    """Build twin cameras that differ only in rotation interpolation (Blender Euler, Blender quaternion, SLERP, SQUAD) and measure them"""
    bl_idname = "qflight.compare"
    bl_label = "Compare"
    bl_options = {"REGISTER", "UNDO"}

    euler_order: bpy.props.EnumProperty(name="Euler Order", items=_ORDER_ITEMS, default="XYZ",
                                        description="Rotation order of the Euler twin (default: the object's own)")
    subframes: bpy.props.IntProperty(**options.COMPARE_SUBFRAMES.op_prop(
        name="Samples per Frame", default=4,
        description=f"Samples per frame of the measurements; {options.COMPARE_SUBFRAMES.accepted}"))
    margin_deg: bpy.props.FloatProperty(**options.GIMBAL_MARGIN.op_prop(
        name="Gimbal Margin (°)", default=5.0,
        description=f"Euler middle angle this close to ±90° counts as gimbal lock; {options.GIMBAL_MARGIN.accepted}"))
    euler_filter: bpy.props.BoolProperty(
        name="Euler Filter", default=False,
        description="Run Blender's Discontinuity (Euler) Filter on the Euler twin, as an animator might")
    bones: bpy.props.CollectionProperty(type=QFLIGHT_PG_bone_name, options={"SKIP_SAVE"},
                                        description="The bone of the active armature to compare (one)")

    poll = classmethod(poll_active_object)

    def invoke(self, context, event):
        targets = operation_targets(self, context, what="the object to compare")
        if targets is None:
            return {"CANCELLED"}
        s, owner = targets[0].settings, targets[0].owner
        mode = s.original_rotation_mode if s.is_baked else owner.rotation_mode
        if mode in core.ORDERS:
            self.euler_order = mode
        return self.execute(context)

    def execute(self, context):
        obj = context.active_object
        if obj is None or is_twin(obj):
            self.report({"ERROR"}, "Select the flight's own object, not a comparison twin")
            return {"CANCELLED"}
        targets = operation_targets(self, context, what="the object to compare")
        if targets is None:
            return {"CANCELLED"}
        if len(targets) != 1:
            self.report({"ERROR"}, f"Compare works on one bone at a time, not {len(targets)}: name one")
            return {"CANCELLED"}
        target = targets[0]
        try:
            request = CompareOptions(self.euler_order, target.settings.location_interpolation,
                                     self.subframes, self.margin_deg, self.euler_filter)
            doc = _run_comparison(target, request)
        except ValueError as exc:
            return report_error(self, exc)
        report_problems(self, twin_lib.comparison_notes(target))
        for m in doc["twins"].values():
            self.report({"INFO"}, m["verdict"])
        if "smoothing" in doc:
            self.report({"INFO"}, smoothing.smoothing_sentence(doc["smoothing"]))
        return {"FINISHED"}


class QFLIGHT_OT_remove_comparison(bpy.types.Operator):
    """Remove the comparison twins (all of them, or the active object's) and the actions made for them"""
    bl_idname = "qflight.remove_comparison"
    bl_label = "Remove Comparison"
    bl_options = {"REGISTER", "UNDO"}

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
                targets = operation_targets(self, context, what="the object whose twins to remove")
                if targets is None:
                    return {"CANCELLED"}
                name = targets[0].name
        n = len(twins_in(name))
        remove_comparison(name)
        self.report({"INFO"}, f"Removed {n} comparison twin{'s' if n != 1 else ''}")
        return {"FINISHED"}


class QFLIGHT_OT_export_metrics(bpy.types.Operator, ExportHelper):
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
    bones: bpy.props.CollectionProperty(type=QFLIGHT_PG_bone_name, options={"SKIP_SAVE"},
                                        description="The compared bone of the active armature (one)")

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
        targets = operation_targets(self, context, what="the compared object")
        if targets is None:
            return {"CANCELLED"}
        target = targets[0]
        if not target.settings.comparison:
            self.report({"ERROR"}, f"'{target.name}' has no comparison: run Compare first")
            return {"CANCELLED"}
        settings = target.settings
        try:
            path = files.blend_relative(self.filepath, bpy.data.filepath, "File Path")
            files.metrics_outputs(path, "File Path", self.plots)
        except ValueError as exc:
            return report_error(self, exc)
        stored = json.loads(settings.comparison)
        twins = twin_lib.twins_of(target.name)
        if set(twins) != set(stored["twins"]):
            self.report({"ERROR"}, "The comparison twins are gone: run Compare again")
            return {"CANCELLED"}
        request = CompareOptions(stored["euler_order"], settings.location_interpolation,
                                 stored["samples_per_frame"], stored["gimbal_margin_deg"])
        metrics, times, evaluated, views = measure.measure_twins(twins, stored["key_frames"], request,
                                                                 stored.get("key_turns_deg"))
        doc = metrics_files.remeasured_document(stored, metrics)
        try:
            paths = metrics_files.write_metrics(doc, evaluated, views, times, path, self.plots)
        except (ValueError, OSError) as exc:
            return report_error(self, exc)
        settings.comparison = json.dumps(doc)             # the panel shows what the files say
        self.report({"INFO"}, "Wrote " + ", ".join(paths))
        return {"FINISHED"}
