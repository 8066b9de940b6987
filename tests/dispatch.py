"""Run a test file again with numpy's optional CPU features turned off (its baseline kernels).

numpy chooses SIMD kernels at run time from what the CPU has; ``NPY_DISABLE_CPU_FEATURES``, set
before numpy is imported, turns the optional ones off (../shared/blender-api-notes.md section
15). So every machine checks both its fastest dispatch and the baseline, in a subprocess.
"""

import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MARK = "QFLIGHT_BASELINE_RUN"          # set in the subprocess: the run that is already the baseline


def optional_cpu_features():
    """numpy's dispatchable (optional) CPU features that this CPU has: with them off, numpy runs its
    baseline kernels (a feature the CPU lacks is left out: numpy would warn that it cannot disable it)."""
    umath = (getattr(np, "_core", None) or np.core)._multiarray_umath
    return [k for k in umath.__cpu_dispatch__ if umath.__cpu_features__.get(k)]


def baseline_run(test_file, *pytest_args, blender=None):
    """pytest on ``test_file`` in a subprocess with numpy's optional CPU features off; ``blender``:
    a real Blender binary to run it in (else this Python). The subprocess first prints
    ``enabled: [...]``, the optional features numpy still uses (none). Returns the CompletedProcess."""
    env = dict(os.environ, NPY_DISABLE_CPU_FEATURES=" ".join(optional_cpu_features()), **{MARK: "1"})
    code = ("import sys, numpy as np; core = getattr(np, '_core', None) or np.core; "
            "print('enabled:', sorted(k for k, v in core._multiarray_umath.__cpu_features__.items() "
            "if v and k in core._multiarray_umath.__cpu_dispatch__), flush=True); import pytest; "
            f"sys.exit(pytest.main(['-q', {test_file!r}, *{list(pytest_args)!r}]))")
    cmd = ([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python-expr", code] if blender
           else [sys.executable, "-c", code])
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env, timeout=600)


def assert_baseline_passes(run, passed):
    """The baseline run used no optional kernel and passed ``passed`` tests."""
    out = run.stdout[-3000:] + run.stderr[-2000:]
    assert "enabled: []" in run.stdout, out
    assert run.returncode == 0 and f"{passed} passed" in run.stdout, out
