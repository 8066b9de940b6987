"""addon.console: Blender's report echoes on stdout are sorted (captured at the file descriptor)."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

SCRIPT = r"""
import ctypes, os, sys
sys.path.insert(0, sys.argv[1])
from addon.console import blender_reports
print("before")
with blender_reports():
    libc = ctypes.CDLL(None)
    libc.printf(b"Info: Saved copy as \".x.qflight-tmp-abcd.blend\"\n")     # C stdio, as Blender prints
    os.write(1, b"Warning: the long turn\n")
    print("Error: already raised as the exception")
    print("00:00.263  blend | Read blend: x")
    print("Color management: a line the CLI does not know")
print("after")
"""


def test_reports_are_sorted_and_blenders_own_lines_pass_through():
    r = subprocess.run([sys.executable, "-c", SCRIPT, ROOT], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == ["before", "Color management: a line the CLI does not know", "after"]
    assert r.stderr.splitlines() == ["qflight: warning: the long turn"]
