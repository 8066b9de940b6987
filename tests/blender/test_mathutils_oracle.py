"""addon.core against Blender's own mathutils (float32 inside: tolerances say so)."""

import numpy as np
import pytest
from mathutils import Euler, Matrix, Quaternion, Vector

from addon import core

F32 = 2e-6          # mathutils computes in float32


@pytest.fixture
def rng():
    return np.random.default_rng(4242)


def unit(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def close_rotation(a, b, tol=F32):
    a, b = np.asarray(a), np.asarray(b)
    return min(np.abs(a - b).max(), np.abs(a + b).max()) <= tol


def test_multiply_and_rotate(rng):
    qa, qb = unit(rng, 50), unit(rng, 50)
    v = rng.normal(size=(50, 3))
    for a, b, x in zip(qa, qb, v):
        assert np.allclose(core.multiply(a, b), tuple(Quaternion(a) @ Quaternion(b)), atol=F32)
        assert np.allclose(core.rotate(a, x), tuple(Quaternion(a) @ Vector(x)), atol=F32 * 4)


def test_matrices(rng):
    for q in unit(rng, 50):
        m = np.array(Quaternion(q).to_matrix())
        assert np.allclose(core.to_matrix(q), m, atol=F32)
        assert close_rotation(core.from_matrix(m), tuple(Matrix(m.tolist()).to_quaternion()))


def test_axis_angle(rng):
    for axis, angle in zip(rng.normal(size=(30, 3)), rng.uniform(-7, 7, 30)):
        assert close_rotation(core.from_axis_angle(axis, angle),
                              tuple(Quaternion(Vector(axis).normalized(), angle)))


@pytest.mark.parametrize("order", core.ORDERS)
def test_euler_orders(order, rng):
    for e in rng.uniform(-4, 4, size=(40, 3)):
        assert close_rotation(core.from_euler(e, order), tuple(Euler(e, order).to_quaternion()))
    for q in unit(rng, 40):
        ours = core.to_euler(q, order)
        theirs = np.array(Quaternion(q).to_euler(order))
        assert np.allclose(ours, theirs, atol=2e-5), (q, ours, theirs)


@pytest.mark.parametrize("order", core.ORDERS)
def test_euler_compatible(order, rng):
    for q, ref in zip(unit(rng, 60), rng.uniform(-9, 9, size=(60, 3))):
        ours = core.to_euler(q, order, compatible=ref)
        theirs = np.array(Quaternion(q).to_euler(order, Euler(ref, order)))
        assert np.allclose(ours, theirs, atol=5e-5), (q, ref, ours, theirs)


@pytest.mark.parametrize("order", core.ORDERS)
def test_euler_gimbal_lock_split(order):
    # At a middle angle of exactly 90° Blender picks one split of the other two angles;
    # core picks the same one.
    axis = {"X": 0, "Y": 1, "Z": 2}
    e = np.zeros(3)
    e[axis[order[0]]], e[axis[order[1]]], e[axis[order[2]]] = 0.5, np.pi / 2, 1.2
    q = core.from_euler(e, order)
    assert np.allclose(core.to_euler(q, order), np.array(Quaternion(q).to_euler(order)), atol=5e-5)


def test_slerp(rng):
    qa, qb = unit(rng, 40), unit(rng, 40)
    for a, b, t in zip(qa, qb, rng.uniform(0, 1, 40)):
        assert close_rotation(core.slerp(a, b, t), tuple(Quaternion(a).slerp(Quaternion(b), t)), 5e-6)


def test_angle_between(rng):
    qa, qb = unit(rng, 40), unit(rng, 40)
    for a, b in zip(qa, qb):
        diff = Quaternion(a).rotation_difference(Quaternion(b)).angle
        assert core.angle_between(a, b) == pytest.approx(min(diff, 2 * np.pi - diff), abs=1e-5)
