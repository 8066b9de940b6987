"""Blender background-mode tests: the bpy wheel's Python, or a real `blender -b`.

With the wheel, an isolated user directory is set before bpy is imported, so no
test ever reads or writes a real user's Blender config (with a real binary,
tools/run_blender_binary_tests.sh sets it before Blender starts).
"""

import os
import subprocess
import sys
import tempfile

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="qflight_bl_user_"))

import bpy  # noqa: E402
import pytest  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

_status = {"code": 0}


def run_cli(args, user, timeout=600):
    """Run the CLI the way a user does: real Blender if this is one, else the wheel's Python,
    with the user resources in ``user``. Returns the ``CompletedProcess`` (text output)."""
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(user))
    if bpy.app.binary_path:
        cmd = [bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code", "1",
               "--python", os.path.join(ROOT, "addon", "cli", "__main__.py"), "--", *args]
    else:
        cmd = [sys.executable, "-m", "addon.cli", *args]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env, timeout=timeout)


def pytest_report_header(config):
    return f"Blender {bpy.app.version_string} (bpy {'binary' if bpy.app.binary_path else 'wheel'}), " \
           f"user resources {os.environ['BLENDER_USER_RESOURCES']}"


@pytest.fixture(autouse=True)
def empty_file():
    bpy.ops.wm.read_homefile(use_empty=True)
    yield


@pytest.fixture
def registered():
    """The add-on registered from the source tree for one test, then unregistered."""
    import addon
    addon.register()
    try:
        yield addon
    finally:
        addon.unregister()


def pytest_sessionfinish(session, exitstatus):
    _status["code"] = int(exitstatus)


def pytest_unconfigure(config):
    # Blender 4.2 segfaults and 4.5 hangs at interpreter exit while Python classes or
    # handlers stay registered (blender-api-notes.md sections 8-9). Leave with the true
    # result instead of meeting that exit.
    if bpy.app.version < (5, 0, 0):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_status["code"])
