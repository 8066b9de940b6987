"""Blender's six Euler orders, against scipy's extrinsic rotations as the oracle.

mathutils itself is the oracle in tests/blender/test_mathutils_oracle.py.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from addon import core
from conftest import random_unit, same_rotation

AXIS = {"X": 0, "Y": 1, "Z": 2}


def scipy_quat(angles, order):
    """Blender order 'ZXY' means turns about the parent Z, then X, then Y: scipy's
    extrinsic (lower-case) sequence 'zxy' with the angles taken in that sequence."""
    idx = [AXIS[a] for a in order]
    r = Rotation.from_euler(order.lower(), np.asarray(angles)[..., idx])
    return r.as_quat()[..., [3, 0, 1, 2]]


@pytest.mark.parametrize("order", core.ORDERS)
def test_from_euler_matches_extrinsic_sequence(order, rng):
    angles = rng.uniform(-4, 4, size=(300, 3))
    assert same_rotation(core.from_euler(angles, order), scipy_quat(angles, order), 1e-12).all()


def test_xyz_means_x_first_then_y_then_z():
    x, y, z = 0.3, -0.7, 1.1
    m = core.to_matrix(core.from_euler([x, y, z], "XYZ"))
    rx = core.to_matrix(core.from_axis_angle([1, 0, 0], x))
    ry = core.to_matrix(core.from_axis_angle([0, 1, 0], y))
    rz = core.to_matrix(core.from_axis_angle([0, 0, 1], z))
    assert np.allclose(m, rz @ ry @ rx, atol=1e-14)


@pytest.mark.parametrize("order", core.ORDERS)
def test_to_euler_round_trip(order, rng):
    q = random_unit(rng, 500)
    e = core.to_euler(q, order)
    assert same_rotation(core.from_euler(e, order), q, 1e-12).all()
    assert np.all(np.abs(e) <= np.pi + 1e-12)


@pytest.mark.parametrize("order", core.ORDERS)
def test_to_euler_picks_the_small_solution(order, rng):
    # Of the two triples for one matrix Blender keeps the smaller sum of |angles|;
    # inside (-90°, 90°) on every axis that is the triple we started from.
    e = rng.uniform(-1.5, 1.5, size=(300, 3))
    assert np.allclose(core.to_euler(core.from_euler(e, order), order), e, atol=1e-10)


@pytest.mark.parametrize("order", core.ORDERS)
def test_compatible_unwraps_a_long_turn(order, rng):
    # A turn of 720° about the order's last axis in 10° steps, converted key by key
    # against the previous key as Blender's keying does, stays continuous.
    axis = np.zeros(3)
    axis[AXIS[order[2]]] = 1
    angles = np.radians(np.arange(0, 721, 10))
    q = core.from_axis_angle(axis, angles)
    prev = np.zeros(3)
    out = []
    for qi in q:
        prev = core.to_euler(qi, order, compatible=prev)
        out.append(prev)
    out = np.array(out)
    assert np.allclose(out[:, AXIS[order[2]]], angles, atol=1e-9)
    assert np.allclose(np.delete(out, AXIS[order[2]], axis=1), 0, atol=1e-9)


@pytest.mark.parametrize("order", core.ORDERS)
def test_compatible_is_same_rotation_and_close(order, rng):
    q = random_unit(rng, 300)
    ref = rng.uniform(-10, 10, size=(300, 3))
    e = core.to_euler(q, order, compatible=ref)
    assert same_rotation(core.from_euler(e, order), q, 1e-12).all()
    assert np.all(np.abs(e - ref) <= np.pi + 1e-9)


@pytest.mark.parametrize("order", core.ORDERS)
def test_gimbal_lock_has_zero_third_angle(order):
    # Middle angle at +90°: Blender sets the third angle to 0 and folds the rest into the first.
    e = np.zeros(3)
    e[AXIS[order[1]]] = np.pi / 2
    e[AXIS[order[0]]] = 0.4
    e[AXIS[order[2]]] = 0.3
    back = core.to_euler(core.from_euler(e, order), order)
    assert back[AXIS[order[2]]] == 0.0
    assert abs(back[AXIS[order[1]]]) == pytest.approx(np.pi / 2)
    assert same_rotation(core.from_euler(back, order), core.from_euler(e, order), 1e-6)
