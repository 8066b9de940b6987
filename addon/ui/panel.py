"""The Flight tab in the 3D viewport's sidebar.

Drawing reads simple properties and :mod:`.panel_state`'s caches only: no JSON is
parsed and no F-curve is read on a redraw.
"""

import math
import textwrap

import bpy

from ..blender.animation.bone_target import BoneTarget
from ..blender.animation.target import Target
from ..blender.animation.twin_marks import source_name
from ..blender.stack.carrier import carried_target
from . import panel_state

WRAP = 40          # characters per line of a sentence in the sidebar (it cuts longer labels short)

__all__ = ["QFLIGHT_UL_key_poses", "QFLIGHT_PT_flight", "draw_flight"]


class QFLIGHT_UL_key_poses(bpy.types.UIList):
    """The key poses of the active object: frame, location, and a turn past 180° kept from the previous pose"""

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.prop(item, "frame", text="", emboss=False)
        row.label(text="({:.2f}, {:.2f}, {:.2f})".format(*item.location))
        turn = math.degrees(math.sqrt(sum(v * v for v in item.turn_vector)))
        if turn > 180.0:
            row.label(text=f"turns {turn:.0f}°")
        elif item.flipped:
            row.label(text="flip", icon="ERROR")


def sentence(layout, text, icon="NONE"):
    """``text`` as labels of at most :data:`WRAP` characters (the icon on the first)."""
    for i, line in enumerate(textwrap.wrap(text, WRAP) or [""]):
        layout.label(text=line, icon=icon if i == 0 else "BLANK1" if icon != "NONE" else "NONE")


def _refusal(layout, obj):
    """Draw why the Flight UI is not shown for ``obj`` and return True, else False."""
    if obj.library is not None or obj.override_library is not None:
        if obj.library is not None:
            lib = bpy.path.basename(obj.library.filepath or obj.library.name)
            layout.label(text=f"'{obj.name}' is linked from {lib}", icon="LIBRARY_DATA_DIRECT")
        else:
            layout.label(text=f"'{obj.name}' is a library override", icon="LIBRARY_DATA_OVERRIDE")
        layout.label(text="Make it local to fly it")
        return True
    source = source_name(obj)
    if source:
        layout.label(text=f"A comparison twin of '{source}'", icon="INFO")
        layout.label(text=f"Select '{source}' to edit its flight")
        return True
    return False


def _draw_keys(layout, obj):
    s = obj.qflight
    layout.label(text=f"Key Poses ({len(s.keys)})")
    row = layout.row()
    row.template_list("QFLIGHT_UL_key_poses", "", s, "keys", s, "active_key", rows=4)
    col = row.column(align=True)
    col.operator("qflight.add_key", icon="ADD", text="")
    sub = col.column(align=True)
    sub.enabled = len(s.keys) > 0
    sub.operator("qflight.remove_key", icon="REMOVE", text="")
    sub.separator()
    sub.operator("qflight.jump_to_key", icon="TIME", text="")
    if not s.keys:
        box = layout.box()
        box.label(text="No key poses yet", icon="INFO")
        sentence(box, "Key the rotation and Capture, or Add Key Pose per frame")
    row = layout.row(align=True)
    row.operator("qflight.capture_keys", icon="IMPORT")
    row.operator("qflight.add_key", text="From View", icon="VIEW_CAMERA").source = "VIEW"
    if (s.original_rotation_mode if s.is_baked else obj.rotation_mode) == "QUATERNION":
        layout.operator("qflight.fix_flips", icon="ORIENTATION_GIMBAL")     # the user's own W, X, Y, Z keys
    layout.prop(s, "aim_target")


def _draw_stack(layout, view):
    """Why a bake or Compare is refused, and what a bake changes in the object's stack."""
    if view.refusal:
        box = layout.box()
        box.alert = True
        sentence(box, view.refusal, icon="ERROR")
    if view.warnings:
        box = layout.box()
        for w in view.warnings:
            sentence(box, w, icon="INFO")


def _draw_problems(layout, context, obj, target):
    """The last operation's refusal or warnings on ``target``, each with a button per bone, object,
    constraint or channel it names (qflight.select_named)."""
    view = panel_state.problems_view(obj, target, context.view_layer)
    if not view.items:
        return
    box = layout.box()
    box.label(text=f"Last {view.operation}" if view.operation else "Last operation")
    for refuses, text, names in view.items:
        col = box.column()
        col.alert = refuses
        sentence(col, text, icon="ERROR" if refuses else "INFO")
        for icon, name in names:
            box.operator("qflight.select_named", text=f"Select {name}", icon=icon).name = name


def _draw_bake(layout, obj, view):
    s = obj.qflight
    col = layout.column()
    col.prop(s, "method")
    if s.method == "SQUAD":
        col.prop(s, "clamp")
    col.prop(s, "timing")
    if s.timing == "CONSTANT_SPEED":
        sub = col.row(align=True)
        sub.prop(s, "ease_in")
        sub.prop(s, "ease_out")
    col.prop(s, "location_interpolation")
    col.prop(s, "subframes")
    col.prop(s, "tolerance_deg")
    col.prop(s, "smooth_deg")
    if s.tolerance_deg > 0 or s.smooth_deg > 0:
        col.prop(s, "location_tolerance")
    row = layout.row(align=True)
    row.scale_y = 1.3
    bake = row.row(align=True)
    bake.enabled = len(s.keys) > 0 and not view.refusal        # the boxes above say why not
    bake.operator("qflight.bake", icon="RENDER_ANIMATION")
    restore = row.row(align=True)
    restore.enabled = s.is_baked
    restore.operator("qflight.restore_keys", icon="LOOP_BACK")
    layout.operator("qflight.live", text="Live: on" if s.live else "Live", icon="REC", depress=s.live)
    if s.is_baked:
        box = layout.box()
        box.label(text=f"Baked: {s.last_keys} keys for {s.last_samples} samples", icon="KEYFRAME")
        box.label(text=f"Max error {s.last_error_deg:.4f}°, {s.last_time_ms:.0f} ms")
        if s.last_jitter_before > 0:
            box.label(text=f"Jitter {s.last_jitter_before:.4f} → {s.last_jitter_after:.4f}°/frame²")
    layout.operator("qflight.measure", icon="DRIVER_ROTATIONAL_DIFFERENCE")
    if s.last_report:
        box = layout.box()
        for line in s.last_report.split(", "):
            box.label(text=line)


def _draw_comparison(layout, obj, stack):
    layout.separator()
    if stack.gimbal:
        box = layout.box()
        box.alert = True
        sentence(box, stack.gimbal, icon="ERROR")
        sentence(box, "Compare shows what it does to the camera")
    view = panel_state.comparison_view(obj)
    row = layout.row(align=True)
    compare = row.row(align=True)
    compare.enabled = len(obj.qflight.keys) >= 2 and not stack.refusal
    compare.operator("qflight.compare", icon="MOD_INSTANCE")
    export = row.row(align=True)
    export.enabled = view is not None
    export.operator("qflight.export_metrics", icon="EXPORT", text="Export")
    row = layout.row(align=True)
    row.enabled = view is not None
    row.operator("qflight.render_comparison", icon="RENDER_ANIMATION")
    row.operator("qflight.remove_comparison", icon="TRASH", text="").only_active = True
    if len(obj.qflight.keys) < 2:
        layout.label(text="Compare needs two or more key poses")
    elif view is None:
        sentence(layout, "Compare to see Blender's interpolation beside SLERP and SQUAD")
    if view is None:
        return
    if view.problem:
        box = layout.box()
        box.alert = True
        sentence(box, view.problem, icon="ERROR")
        return
    grid = layout.grid_flow(row_major=True, columns=4, even_columns=True, align=True)
    for cell in view.HEAD:
        grid.label(text=cell)
    for row_cells in view.rows:
        for cell in row_cells:
            grid.label(text=cell)
    box = layout.box()
    for line in view.verdicts:
        sentence(box, line)
    for line in view.warnings:
        sentence(box, line, icon="ERROR")


def _bone_of(layout, obj):
    """The bone the tab flies for ``obj`` (an armature's active bone in Pose Mode, or the bone that
    turns an object carried by a bone), None for the object itself; False after drawing why not."""
    if obj.type == "ARMATURE":
        active = obj.data.bones.active
        if obj.mode != "POSE" or active is None or obj.pose.bones.get(active.name) is None:
            layout.label(text=f"'{obj.name}' is an armature", icon="ARMATURE_DATA")
            sentence(layout, "Enter Pose Mode and click a bone to fly it (its key poses, bake, compare)")
            return False
        return BoneTarget(obj, active.name)
    try:
        return carried_target(obj)
    except ValueError as exc:
        box = layout.box()
        box.alert = True
        sentence(box, str(exc), icon="ERROR")
        return False


def _draw_bone(layout, context, obj, target):
    pb = target.owner
    if obj.type == "ARMATURE":
        layout.label(text=f"Bone '{target.bone_name}' of '{obj.name}'", icon="BONE_DATA")
    else:
        layout.label(text=f"'{obj.name}' rides bone '{target.bone_name}'", icon="BONE_DATA")
        sentence(layout, f"Its world rotation is baked into that bone of '{target.id.name}'")
    stack = panel_state.stack_view(obj, target)
    _draw_keys(layout, pb)
    _draw_stack(layout, stack)
    _draw_bake(layout, pb, stack)
    _draw_problems(layout, context, obj, target)
    if obj.type == "ARMATURE":
        row = layout.row(align=True)
        row.operator("qflight.capture_keys", text="Capture Selected Bones", icon="IMPORT").selected_bones = True
        row.operator("qflight.bake", text="Bake Selected Bones", icon="RENDER_ANIMATION").selected_bones = True
    _draw_comparison(layout, pb, stack)


def draw_flight(layout, context):
    """Draw the Flight tab for ``context.active_object`` (or its active pose bone) into ``layout``."""
    obj = context.active_object
    if obj is None:
        layout.label(text="Select the camera (or object) to fly", icon="INFO")
        return
    if _refusal(layout, obj):
        return
    bone = _bone_of(layout, obj)
    if bone is False:
        return
    if bone is not None:
        _draw_bone(layout, context, obj, bone)
        return
    if obj.type != "CAMERA":
        kind = obj.type.lower().replace("_", " ")
        article = "an" if kind[0] in "aeiou" else "a"
        layout.label(text=f"'{obj.name}' is {article} {kind}, not a camera", icon="INFO")
        layout.label(text="Its rotation bakes and compares as a camera's would")
    stack = panel_state.stack_view(obj)
    _draw_keys(layout, obj)
    _draw_stack(layout, stack)
    _draw_bake(layout, obj, stack)
    _draw_problems(layout, context, obj, Target(obj))
    _draw_comparison(layout, obj, stack)


class QFLIGHT_PT_flight(bpy.types.Panel):
    """Key poses, SLERP/SQUAD bake and the comparison with Blender's own interpolation"""
    bl_label = "Quaternion Flight"
    bl_idname = "QFLIGHT_PT_flight"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Flight"

    def draw(self, context):
        draw_flight(self.layout, context)
