"""Quaternion Flight's numerical core: numpy only, no bpy, no mathutils.

Quaternions are scalar-first ``(w, x, y, z)`` float64 arrays of shape ``(..., 4)``;
times are in frames. Everything here is importable from plain CPython as
``addon.core``; the Blender side (``addon.blender``) calls it, never the reverse.
"""

from .algebra import multiply, conjugate, norm, normalize, inverse, dot, exp, log, power
from .rotation import (rotate, to_matrix, from_matrix, from_axis_angle, to_axis_angle,
                       angle_between, make_continuous, look_at)
from .euler import ORDERS, from_euler, to_euler
from .slerp import slerp
from .sampling import METHODS, sample, squad
from .grid import sample_grid
from .derivatives import derivative, angular_velocity
from .flight import Flight, TIMINGS

__all__ = [
    "multiply", "conjugate", "norm", "normalize", "inverse", "dot", "exp", "log", "power",
    "rotate", "to_matrix", "from_matrix", "from_axis_angle", "to_axis_angle",
    "angle_between", "make_continuous", "look_at",
    "ORDERS", "from_euler", "to_euler",
    "slerp", "squad", "METHODS", "sample", "sample_grid", "derivative", "angular_velocity",
    "Flight", "TIMINGS",
]
