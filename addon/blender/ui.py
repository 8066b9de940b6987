"""The Flight tab in the 3D viewport's sidebar."""

import json

import bpy

from .gimbal import near_gimbal_lock

__all__ = ["QFLIGHT_UL_key_poses", "QFLIGHT_PT_flight"]


class QFLIGHT_UL_key_poses(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.prop(item, "frame", text="", emboss=False)
        row.label(text="({:.2f}, {:.2f}, {:.2f})".format(*item.location))


class QFLIGHT_PT_flight(bpy.types.Panel):
    bl_label = "Quaternion Flight"
    bl_idname = "QFLIGHT_PT_flight"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Flight"

    def draw(self, context):
        layout = self.layout
        obj = context.active_object
        if obj is None:
            layout.label(text="Select the camera (or object) to fly", icon="INFO")
            return
        s = obj.qflight
        layout.label(text="Key Poses")
        row = layout.row()
        row.template_list("QFLIGHT_UL_key_poses", "", s, "keys", s, "active_key", rows=4)
        col = row.column(align=True)
        col.operator("qflight.add_key", icon="ADD", text="")
        col.operator("qflight.remove_key", icon="REMOVE", text="")
        col.separator()
        col.operator("qflight.jump_to_key", icon="TIME", text="")
        row = layout.row(align=True)
        row.operator("qflight.capture_keys", icon="IMPORT")
        row.operator("qflight.add_key", text="From View", icon="VIEW_CAMERA").source = "VIEW"
        layout.prop(s, "aim_target")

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
        if s.tolerance_deg > 0:
            col.prop(s, "location_tolerance")
        row = layout.row(align=True)
        row.scale_y = 1.3
        row.operator("qflight.bake", icon="RENDER_ANIMATION")
        row.operator("qflight.restore_keys", icon="LOOP_BACK")
        if s.is_baked:
            box = layout.box()
            box.label(text=f"{s.last_keys} keys for {s.last_samples} samples", icon="KEYFRAME")
            box.label(text=f"Max error {s.last_error_deg:.4f}°, {s.last_time_ms:.0f} ms")
        layout.operator("qflight.measure", icon="DRIVER_ROTATIONAL_DIFFERENCE")
        if s.last_report:
            box = layout.box()
            for line in s.last_report.split(", "):
                box.label(text=line)
        self.draw_comparison(layout, obj)

    @staticmethod
    def draw_comparison(layout, obj):
        layout.separator()
        warning = near_gimbal_lock(obj)
        if warning:
            box = layout.box()
            box.label(text=warning, icon="ERROR")
            box.label(text="Compare shows what it does to the camera")
        row = layout.row(align=True)
        row.operator("qflight.compare", icon="MOD_INSTANCE")
        row.operator("qflight.export_metrics", icon="EXPORT", text="Export")
        layout.operator("qflight.render_comparison", icon="RENDER_ANIMATION")
        if not obj.qflight.comparison:
            return
        doc = json.loads(obj.qflight.comparison)
        grid = layout.grid_flow(row_major=True, columns=4, even_columns=True, align=True)
        for head in ("Twin", "Peak °/fr", "Key jump", "Gimbal fr"):
            grid.label(text=head)
        for kind, m in doc["twins"].items():
            grid.label(text=kind if kind in ("SLERP", "SQUAD") else kind.title())
            grid.label(text=f"{m['peak_speed_deg_per_frame']:.2f}")
            grid.label(text=f"{m['max_key_velocity_jump_deg_per_frame']:.2f}")
            grid.label(text=str(m["gimbal_frame_count"]) if kind == "EULER" else "–")
        box = layout.box()
        for m in doc["twins"].values():
            box.label(text=m["verdict"])
