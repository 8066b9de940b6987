"""``python -m addon.cli COMMAND ...`` (bpy wheel) or
``blender -b --python-exit-code 1 --python addon/cli/__main__.py -- COMMAND ...`` (real Blender)."""

import os
import sys

if __package__ in (None, ""):                        # blender --python addon/cli/__main__.py
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from addon.cli import main  # noqa: E402

code = main()
sys.stdout.flush()
sys.stderr.flush()
os._exit(code)           # Blender 4.2/4.5 crash or hang at exit otherwise (notes section 8)
