"""The live flight's follow-up: a depsgraph handler that notices an edit, a timer that re-bakes.

The handler costs a digest per live target (:func:`addon.blender.operations.live.pending`) and does
nothing for files without one, while a re-bake runs, while playing or rendering. It schedules
:func:`addon.blender.operations.live.refresh_all` shortly after the edit (``bpy.app.timers``); the
bpy module runs no timers, so tests call ``refresh_all`` themselves and read :data:`scheduled`.
"""

import bpy
from bpy.app.handlers import persistent

from ..blender.operations import live as live_op

__all__ = ["DELAY_S", "scheduled", "on_depsgraph_update", "on_load", "run_refresh", "sync", "register",
           "unregister"]

DELAY_S = 0.15            # "shortly after the edit": one re-bake for a burst of updates (a drag)
scheduled = {"count": 0}  # how many times the handler scheduled a re-bake (tests read it)


def _playing_or_rendering():
    screen = getattr(bpy.context, "screen", None)
    if screen is not None and screen.is_animation_playing:
        return True
    return hasattr(bpy.app, "is_job_running") and bpy.app.is_job_running("RENDER")


def run_refresh():
    """The timer: re-bake the live targets that changed (again later while playing or rendering)."""
    if _playing_or_rendering():
        return DELAY_S
    live_op.refresh_all()
    return None


@persistent
def on_depsgraph_update(scene, depsgraph=None):
    if live_op.busy() or _playing_or_rendering():
        return
    if depsgraph is not None and not any(isinstance(u.id, (bpy.types.Action, bpy.types.Object))
                                         for u in depsgraph.updates):
        return
    if not live_op.pending():
        return
    scheduled["count"] += 1
    if not bpy.app.timers.is_registered(run_refresh):
        bpy.app.timers.register(run_refresh, first_interval=DELAY_S)


def sync():
    """The depsgraph handler there exactly while the open file has a live target: a file without Live
    runs no Python on its depsgraph updates (a render's frames included, where a Ctrl-C landing in a
    handler would be printed and lost instead of stopping the render)."""
    handlers = bpy.app.handlers.depsgraph_update_post
    want = bool(live_op.live_targets())
    if want and on_depsgraph_update not in handlers:
        handlers.append(on_depsgraph_update)
    elif not want and on_depsgraph_update in handlers:
        handlers.remove(on_depsgraph_update)


@persistent
def on_load(*_):
    """After a file is opened: the handler if it has live targets."""
    sync()


def register():
    if on_load not in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.append(on_load)
    sync()


def unregister():
    if on_load in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(on_load)
    if on_depsgraph_update in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.remove(on_depsgraph_update)
    if bpy.app.timers.is_registered(run_refresh):
        bpy.app.timers.unregister(run_refresh)
