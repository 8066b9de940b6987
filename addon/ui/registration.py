"""Explicit registration: one ``classes`` tuple, reverse order on unregister."""

import bpy

from .operators.bake import QFLIGHT_OT_bake, QFLIGHT_OT_restore_keys
from .operators.compare import QFLIGHT_OT_compare, QFLIGHT_OT_export_metrics, QFLIGHT_OT_remove_comparison
from .operators.farm import QFLIGHT_OT_compose_prepared
from .operators.render import QFLIGHT_OT_render_comparison
from .operators.samples import QFLIGHT_MT_add_sample, QFLIGHT_OT_add_sample, menu_func
from .operators.keys import (QFLIGHT_OT_add_key, QFLIGHT_OT_capture_keys, QFLIGHT_OT_jump_to_key,
                             QFLIGHT_OT_remove_key)
from .operators.measure import QFLIGHT_OT_measure
from .operators.flips import QFLIGHT_OT_fix_flips, graph_channel_menu
from .operators.live import QFLIGHT_OT_live
from .operators.select import QFLIGHT_OT_select_named
from .properties import QFLIGHT_PG_bone_name, QFLIGHT_PG_key_pose, QFLIGHT_PG_object, QFLIGHT_PG_problem
from . import gltf_export, live_handlers, panel_state
from .panel import QFLIGHT_PT_flight, QFLIGHT_UL_key_poses

__all__ = ["classes", "register", "unregister"]

# PropertyGroups first, the key pose before the group that holds a collection of it.
classes = (
    QFLIGHT_PG_bone_name,
    QFLIGHT_PG_key_pose,
    QFLIGHT_PG_problem,
    QFLIGHT_PG_object,
    QFLIGHT_OT_capture_keys,
    QFLIGHT_OT_add_key,
    QFLIGHT_OT_remove_key,
    QFLIGHT_OT_jump_to_key,
    QFLIGHT_OT_bake,
    QFLIGHT_OT_restore_keys,
    QFLIGHT_OT_live,
    QFLIGHT_OT_measure,
    QFLIGHT_OT_fix_flips,
    QFLIGHT_OT_compare,
    QFLIGHT_OT_export_metrics,
    QFLIGHT_OT_remove_comparison,
    QFLIGHT_OT_render_comparison,
    QFLIGHT_OT_compose_prepared,
    QFLIGHT_OT_select_named,
    QFLIGHT_OT_add_sample,
    QFLIGHT_MT_add_sample,
    QFLIGHT_UL_key_poses,
    QFLIGHT_PT_flight,
)

_register_classes, _unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    _register_classes()
    bpy.types.Object.qflight = bpy.props.PointerProperty(type=QFLIGHT_PG_object)
    bpy.types.PoseBone.qflight = bpy.props.PointerProperty(type=QFLIGHT_PG_object)
    bpy.types.VIEW3D_MT_add.append(menu_func)
    bpy.types.GRAPH_MT_channel.append(graph_channel_menu)
    gltf_export.register()
    live_handlers.register()


def unregister():
    live_handlers.unregister()
    gltf_export.unregister()
    bpy.types.GRAPH_MT_channel.remove(graph_channel_menu)
    bpy.types.VIEW3D_MT_add.remove(menu_func)            # by identity
    del bpy.types.PoseBone.qflight
    del bpy.types.Object.qflight
    _unregister_classes()
    panel_state.clear()
