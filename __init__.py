# Quaternion Flight extension entry point. Blender requires __init__.py next to
# blender_manifest.toml (../shared/blender-api-notes.md section 7); the code lives in
# addon/, which this shim re-exports. Imported as a plain module (pytest, in a checkout
# whose folder name is no Python identifier, e.g. "qflight-ci"), it has no package and
# re-exports nothing.
if __package__:
    from .addon import register, unregister  # noqa: F401

    def __getattr__(name):       # the glTF exporter's user extension (addon/__init__.py)
        from . import addon
        return getattr(addon, name)
