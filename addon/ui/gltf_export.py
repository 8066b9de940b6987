"""The "Quaternion Flight" section of the glTF exporter's sidebar and its scene settings.

5.0 and 4.5's exporter draws the sections in ``io_scene_gltf2.exporter_extension_layout_draw``;
where that is missing (4.2) a panel in the file browser's sidebar shows it while the glTF export runs."""

import bpy

from ..blender.gltf.extension import draw_panel

__all__ = ["QFLIGHT_PG_gltf", "register", "unregister"]

_KEY = "Quaternion Flight"


class QFLIGHT_PG_gltf(bpy.types.PropertyGroup):
    enabled: bpy.props.BoolProperty(
        name="Exact Flights", default=True,
        description="Write each baked flight's rotation from its own keys (CUBICSPLINE, hemisphere-continuous), "
                    "so that glTF viewers play what Blender plays; nothing changes in a scene without flights")
    linear: bpy.props.BoolProperty(
        name="Linear", default=False,
        description="Write slerp samples (LINEAR) within the bake's tolerance instead of the flight's own keys")


class QFLIGHT_PT_gltf_export(bpy.types.Panel):
    bl_space_type = "FILE_BROWSER"
    bl_region_type = "TOOL_PROPS"
    bl_label = "Quaternion Flight"
    bl_parent_id = "FILE_PT_operator"

    @classmethod
    def poll(cls, context):
        op = getattr(context.space_data, "active_operator", None)
        return op is not None and op.bl_idname == "EXPORT_SCENE_OT_gltf"

    def draw(self, context):
        draw_panel(context, self.layout)


def _layouts():
    try:
        import io_scene_gltf2
    except ImportError:
        return None
    return getattr(io_scene_gltf2, "exporter_extension_layout_draw", None)


def register():
    bpy.utils.register_class(QFLIGHT_PG_gltf)
    bpy.types.Scene.qflight_gltf = bpy.props.PointerProperty(type=QFLIGHT_PG_gltf)
    layouts = _layouts()
    if layouts is not None:
        layouts[_KEY] = draw_panel
    else:
        bpy.utils.register_class(QFLIGHT_PT_gltf_export)


def unregister():
    layouts = _layouts()
    if layouts is not None:
        layouts.pop(_KEY, None)
    elif getattr(QFLIGHT_PT_gltf_export, "is_registered", False):
        bpy.utils.unregister_class(QFLIGHT_PT_gltf_export)
    del bpy.types.Scene.qflight_gltf
    bpy.utils.unregister_class(QFLIGHT_PG_gltf)
