"""Running a farm job in the tests: ``openjd`` (openjd-cli, requirements/blender.txt) and a Blender
command a job can name (this Blender, or the bpy wheel through tools/bpy_blender.py, with Quaternion
Flight enabled)."""

import os
import shutil
import stat
import subprocess
import sys

import bpy

from conftest import ROOT

OPENJD = shutil.which("openjd", path=os.path.dirname(sys.executable)) or shutil.which("openjd")


def openjd(*args):
    assert OPENJD, "openjd-cli is not installed: pip install -r requirements/blender.txt"
    return subprocess.run([OPENJD, *args], capture_output=True, text=True, timeout=900)


def blender_command(tmp_path):
    """An executable a job can name as its Blender: this Blender with Quaternion Flight enabled."""
    path = tmp_path / "blender"
    if bpy.app.binary_path:
        enable = f"import sys; sys.path.insert(0, {ROOT!r}); import addon; addon.register()"
        body = f'exec "{bpy.app.binary_path}" --factory-startup --python-expr "{enable}" "$@"\n'
    else:
        body = f'exec "{sys.executable}" "{os.path.join(ROOT, "tools", "bpy_blender.py")}" "$@"\n'
    path.write_text("#!/bin/sh\n" + body)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return str(path)
