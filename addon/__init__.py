"""Quaternion Flight: SLERP and SQUAD camera orientations baked into ordinary keyframes.

This module imports no bpy at module level, so ``addon.core`` (numpy only) can be
used from plain CPython. Blender calls :func:`register` / :func:`unregister`.
"""

__all__ = ["register", "unregister"]


def register():
    from .ui import registration
    registration.register()


def unregister():
    from .ui import registration
    registration.unregister()
