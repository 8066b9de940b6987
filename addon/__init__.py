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


def __getattr__(name):
    # The glTF exporter looks for this class on every enabled add-on's module (docs/gltf.md); loaded
    # on first use, so that importing the package still imports no bpy.
    if name == "glTF2ExportUserExtension":
        from .blender.gltf.extension import glTF2ExportUserExtension
        return glTF2ExportUserExtension
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
