"""Operators: thin adapters that read properties, call the library and report."""


def poll_active_object(cls, context):
    """Shared ``poll``: the operators act on the active object."""
    if context.active_object is None:
        cls.poll_message_set("No active object")
        return False
    return True


def file_path_options():
    """``options`` of a FILE_PATH property that takes Blender's ``//`` (the option exists from 4.5 on;
    without it 4.5+ warns about every ``//`` path)."""
    import bpy
    return {"PATH_SUPPORTS_BLEND_RELATIVE"} if bpy.app.version >= (4, 5, 0) else set()
