"""The Flight tab in the 3D viewport's sidebar."""

import bpy

__all__ = ["QFLIGHT_PT_flight"]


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
            layout.label(text="Select an object with rotation keys", icon="INFO")
            return
        settings = obj.qflight
        layout.prop(settings, "method")
        layout.prop(settings, "subframes")
        layout.operator("qflight.measure", icon="DRIVER_ROTATIONAL_DIFFERENCE")
        if settings.last_report:
            box = layout.box()
            for line in settings.last_report.split(", "):
                box.label(text=line)
