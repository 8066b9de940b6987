"""Entry point for a real Blender: `blender -b --python tests/blender/run_in_blender.py -- ARGS`.

Runs pytest with ARGS inside Blender and exits with pytest's result (non-zero on any
failure, and 1 if pytest itself cannot be imported).
"""

import os
import sys

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else ["tests/blender"]
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
try:
    import pytest
except ImportError as exc:
    print(f"pytest is not importable by Blender's Python: {exc}", file=sys.stderr)
    sys.exit(1)
code = int(pytest.main(["-p", "no:cacheprovider", *argv]))
sys.stdout.flush()
sys.stderr.flush()
os._exit(code)       # skip the 4.2/4.5 exit crash or hang (blender-api-notes.md section 8)
