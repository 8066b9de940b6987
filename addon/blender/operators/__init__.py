"""Operators: thin adapters that read properties, call the library and report."""


def poll_active_object(cls, context):
    """Shared ``poll``: the operators act on the active object."""
    if context.active_object is None:
        cls.poll_message_set("No active object")
        return False
    return True
