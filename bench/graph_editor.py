"""Blender's own Graph Editor operators, run headless by the benches (a bpy Python only).

The peers the benches compare against (Decimate, Smooth Keys, Butterworth Smooth) are Graph
Editor operators: they need a Graph Editor area, a region and the object selected. This
turns the window's first area into one for the call and puts it back.
"""

import time

import bpy

from addon.blender.animation import actions

__all__ = ["graph_op"]


def graph_op(obj, name, data_path, **kw):
    """``bpy.ops.graph.<name>(**kw)`` on every key of ``obj``'s F-curves of ``data_path`` (the others
    hidden, and shown again after), headless. Returns the operator's seconds."""
    ctx = bpy.context
    area = ctx.window.screen.areas[0]
    old = area.type
    obj.select_set(True)
    ctx.view_layer.objects.active = obj
    for fc in actions.object_fcurves(obj):
        fc.select, fc.hide = fc.data_path == data_path, fc.data_path != data_path
    try:
        area.type = "GRAPH_EDITOR"
        region = next(r for r in area.regions if r.type == "WINDOW")
        with ctx.temp_override(window=ctx.window, area=area, region=region, space_data=area.spaces.active,
                               active_object=obj, selected_objects=[obj], selected_editable_objects=[obj]):
            bpy.ops.graph.select_all(action="SELECT")
            t0 = time.perf_counter()
            getattr(bpy.ops.graph, name)(**kw)
            return time.perf_counter() - t0
    finally:
        area.type = old
        for fc in actions.object_fcurves(obj):
            fc.hide = False
