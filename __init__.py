# Quaternion Flight extension entry point. Blender requires __init__.py next to
# blender_manifest.toml (../shared/blender-api-notes.md section 7); the code lives in
# addon/, which this shim re-exports.
from .addon import register, unregister  # noqa: F401
