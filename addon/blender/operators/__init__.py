"""Operators: thin adapters that read properties, call the library and report."""


def poll_active_object(cls, context):
    """Shared ``poll``: the operators act on the active object."""
    if context.active_object is None:
        cls.poll_message_set("No active object")
        return False
    return True


def twin_refused(op, obj):
    """Report and return True when ``obj`` is a comparison twin: its keys are Compare's, not the user's."""
    if obj is not None and obj.get("qflight_twin"):
        op.report({"ERROR"}, f"'{obj.name}' is a comparison twin of '{obj.get('qflight_twin_of')}': "
                             f"select '{obj.get('qflight_twin_of')}' itself (Remove Comparison deletes the twins)")
        return True
    return False


def file_path_options():
    """``options`` of a FILE_PATH property that takes Blender's ``//`` (the option exists from 4.5 on;
    without it 4.5+ warns about every ``//`` path)."""
    import bpy
    return {"PATH_SUPPORTS_BLEND_RELATIVE"} if bpy.app.version >= (4, 5, 0) else set()
