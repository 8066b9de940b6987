"""The transcendental functions of Blender's cubic solve, two ways (numpy only).

Blender's ``sqrt3d`` and ``solve_cubic`` call the C library's double ``exp``, ``log``,
``cos`` and ``acos``. numpy's ufuncs for them run kernels of numpy's own where the CPU
has them (AVX-512 on x86-64: numpy's ``__cpu_dispatch__``), whose results
differ from the C library's in the last bit now and then; elsewhere they call the C
library. So a solve runs with :data:`NUMPY` (fast, on whole arrays), and the few values
whose float32 root the difference could move are solved again with :data:`C`, the C
library through Python's ``math`` (what Blender calls, on every CPU), one value at a time.

:data:`ULPS` bounds how far either may be off in its last place: numpy documents 4 units
for its SIMD kernels, glibc under 1. The spreads below are how far two results of the
same expression may lie apart when each library is that far off.
"""

import math

import numpy as np

__all__ = ["Library", "NUMPY", "C", "ULPS", "EPS", "sqrt3d", "sqrt3d_spread"]

ULPS = 8.0           # units in the last place any exp, log, cos or acos in use may be off (twice numpy's 4)
EPS = 2.0 ** -52     # EPS |x| >= ulp(x) for every normal double x


class Library:
    """``exp``, ``log``, ``cos``, ``acos`` on float64 arrays, and whether they are numpy's ufuncs."""

    def __init__(self, exp, log, cos, acos, vectorized):
        self.exp, self.log, self.cos, self.acos, self.vectorized = exp, log, cos, acos, vectorized


def _c(f, domain_error):
    """The C library's ``f`` over an array (``math``, value by value), with C's result where
    ``math`` raises instead: ``inf`` on overflow, ``domain_error(v)`` outside the domain."""
    def one(v):
        try:
            return f(v)
        except OverflowError:
            return math.inf
        except ValueError:
            return domain_error(v)
    vec = np.frompyfunc(one, 1, 1)
    return lambda a: vec(a).astype(np.float64) if np.size(a) else np.zeros(np.shape(a))


NUMPY = Library(np.exp, np.log, np.cos, np.arccos, True)
C = Library(_c(math.exp, lambda v: math.nan), _c(math.log, lambda v: -math.inf if v == 0 else math.nan),
            _c(math.cos, lambda v: math.nan), _c(math.acos, lambda v: math.nan), False)


def sqrt3d(v, lib):
    """Blender's ``sqrt3d``: ``exp(log|v| / 3)`` with the sign of ``v``, 0 at 0. Returns the cube
    root and the log it came from (for :func:`sqrt3d_spread`)."""
    log = lib.log(np.abs(v))
    return np.where(v == 0.0, 0.0, np.copysign(lib.exp(log / 3.0), v)), log


def sqrt3d_spread(c, log):
    """How far two libraries' :func:`sqrt3d` ``c`` (with its ``log``) may lie apart: the logs up to
    2 ULPS ulp(log) apart, so the quotients by 3 that far over 3 plus one rounding, and exp's
    relative error on top: |Δc| <= |c| EPS ((2 ULPS + 1) |log| / 3 + 2 ULPS)."""
    spread = np.abs(log)
    spread *= (2 * ULPS + 1) / 3 * EPS
    spread += 2 * ULPS * EPS
    spread *= np.abs(c)
    return spread
