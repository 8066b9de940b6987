"""core.from_matrix against mathutils' Matrix.to_quaternion on scaled and sheared matrices."""

import numpy as np
from mathutils import Matrix

from addon import core


def test_scaled_column_scaled_and_sheared_matrices_as_blender_reads_them():
    rng = np.random.default_rng(11)
    worst = 0.0
    for k in range(3000):
        q = rng.normal(size=4)
        r = core.to_matrix(q)
        shear = np.eye(3)
        shear[np.triu_indices(3, 1)] = rng.uniform(-1, 1, 3)
        m = (r * rng.uniform(0.01, 100), r * rng.uniform(0.1, 10, 3), r @ shear * rng.uniform(0.5, 2, 3))[k % 3]
        blender = np.array(Matrix(m.tolist()).to_quaternion())
        worst = max(worst, float(core.angle_between(core.from_matrix(m), blender)))
    assert worst < 1e-6                 # float32 inside mathutils; the 3x3 read back as Blender does
