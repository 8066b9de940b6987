"""The package layout users and later code rely on."""

import subprocess
import sys

from conftest import random_unit

EXPORTED = ["multiply", "conjugate", "norm", "normalize", "inverse", "dot", "exp", "log", "power",
            "rotate", "to_matrix", "from_matrix", "from_axis_angle", "to_axis_angle", "from_euler",
            "to_euler", "angle_between", "make_continuous", "slerp", "squad", "sample",
            "derivative", "angular_velocity"]


def test_core_exports_the_documented_names():
    from addon import core
    for name in EXPORTED:
        assert callable(getattr(core, name)), name
        assert name in core.__all__
        assert getattr(core, name).__doc__, f"{name} has no docstring"


def test_importing_addon_and_core_needs_no_bpy():
    code = ("import sys, addon, addon.core, addon.samples.flights; "
            "assert 'bpy' not in sys.modules and 'mathutils' not in sys.modules; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "ok"


def test_core_results_are_float64_and_component_major(rng):
    from addon import core
    q = core.sample(random_unit(rng, 4), [0, 1, 2, 3], [0.5, 1.5, 2.5], "SQUAD")
    assert q.dtype == "float64" and q.shape == (3, 4)
    assert q[:, 0].flags["C_CONTIGUOUS"]           # a channel is contiguous, as F-curve writes want
