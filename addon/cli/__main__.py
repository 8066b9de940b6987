"""``python -m addon.cli COMMAND ...`` (bpy wheel) or
``blender -b --python-exit-code 1 --python addon/cli/__main__.py -- COMMAND ...`` (real Blender)."""

import os
import sys

if __package__ in (None, ""):                        # blender --python addon/cli/__main__.py
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from addon.cli import main  # noqa: E402


def _remove_blender_tempdir():
    """Remove the ``blender_XXXXXX`` folder Blender made for this process in the system temporary
    directory (``bpy.app.tempdir``): ``os._exit`` skips Blender's own cleanup of it. Any other
    folder (a temporary directory set in the preferences) is left alone."""
    import shutil
    import tempfile
    bpy = sys.modules.get("bpy")                     # a command line refused before bpy: nothing made
    folder = getattr(getattr(bpy, "app", None), "tempdir", "") if bpy is not None else ""
    if not folder:
        return
    folder = os.path.realpath(folder)
    if (os.path.basename(folder).startswith("blender_")
            and os.path.dirname(folder) == os.path.realpath(tempfile.gettempdir())):
        shutil.rmtree(folder, ignore_errors=True)


code = main()
sys.stdout.flush()
sys.stderr.flush()
_remove_blender_tempdir()
os._exit(code)           # Blender 4.2/4.5 crash or hang at exit otherwise (notes section 8)
