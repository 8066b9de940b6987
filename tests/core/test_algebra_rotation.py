"""Algebraic and rotation properties, checked with hypothesis and at several scales."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from addon import core
from conftest import quats, random_unit, same_rotation


@given(quats(), quats(), quats())
def test_product_is_associative(a, b, c):
    lhs = core.multiply(core.multiply(a, b), c)
    rhs = core.multiply(a, core.multiply(b, c))
    assert np.allclose(lhs, rhs, atol=1e-12)


@given(quats(), quats())
def test_norm_is_multiplicative(a, b):
    assert core.norm(core.multiply(a, b)) == pytest.approx(core.norm(a) * core.norm(b), rel=1e-12)


@given(quats(), quats())
def test_conjugate_of_product_reverses_order(a, b):
    assert np.allclose(core.conjugate(core.multiply(a, b)),
                       core.multiply(core.conjugate(b), core.conjugate(a)), atol=1e-14)


@given(quats(), st.floats(1e-6, 1e6))
def test_normalize_and_inverse_at_many_scales(q, scale):
    u = core.normalize(q * scale)
    assert core.norm(u) == pytest.approx(1.0, abs=1e-14)
    assert np.allclose(core.multiply(q * scale, core.inverse(q * scale)), [1, 0, 0, 0], atol=1e-12)


@given(quats())
def test_exp_log_round_trip(q):
    assert np.allclose(core.exp(core.log(q)), q, atol=1e-12)


@given(quats(), st.floats(-3, 3), st.floats(-3, 3))
def test_powers_add_exponents(q, s, t):
    q = core.normalize(q)
    assert same_rotation(core.multiply(core.power(q, s), core.power(q, t)), core.power(q, s + t), 1e-10)


def test_broadcasting_like_ufuncs(rng):
    a = rng.normal(size=(5, 1, 4))
    b = rng.normal(size=(3, 4))
    assert core.multiply(a, b).shape == (5, 3, 4)
    assert core.dot(a, b).shape == (5, 3)
    assert core.rotate(a, rng.normal(size=(3, 3))).shape == (5, 3, 3)
    assert core.power(b, np.array([0.5, 1.0, 2.0])).shape == (3, 4)
    assert core.to_matrix(a).shape == (5, 1, 3, 3)


@given(quats(), st.lists(st.floats(-10, 10), min_size=3, max_size=3))
def test_rotate_equals_matrix_and_keeps_length(q, v):
    v = np.array(v)
    r = core.rotate(q, v)
    assert np.allclose(r, core.to_matrix(q) @ v, atol=1e-12)
    assert np.linalg.norm(r) == pytest.approx(np.linalg.norm(v), abs=1e-12)


@given(quats())
def test_matrix_round_trip(q):
    m = core.to_matrix(q)
    assert np.allclose(m @ m.T, np.eye(3), atol=1e-13) and np.linalg.det(m) == pytest.approx(1)
    assert same_rotation(core.from_matrix(m), core.normalize(q), 1e-12)


@pytest.mark.parametrize("axis", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -1, 1]])
@pytest.mark.parametrize("angle", [0.0, 1e-9, 0.5, np.pi / 2, np.pi - 1e-9, np.pi])
def test_from_matrix_robust_for_every_trace(axis, angle):
    # trace runs from 3 (identity) to −1 (half turns) across these cases
    q = core.from_axis_angle(axis, angle)
    got = core.from_matrix(core.to_matrix(q))
    assert same_rotation(got, q, 1e-12) and got[0] >= 0


def test_axis_angle_round_trip_and_identity(rng):
    q = random_unit(rng, 200)
    axis, angle = core.to_axis_angle(q)
    assert np.all((angle >= 0) & (angle <= np.pi))
    assert same_rotation(core.from_axis_angle(axis, angle), q, 1e-12).all()
    axis, angle = core.to_axis_angle([1, 0, 0, 0])
    assert np.array_equal(axis, [0, 1, 0]) and angle == 0


def test_angle_between(rng):
    a = random_unit(rng, 100)
    axis = rng.normal(size=(100, 3))
    ang = rng.uniform(0, np.pi, 100)
    b = core.multiply(a, core.from_axis_angle(axis, ang))
    assert np.allclose(core.angle_between(a, b), ang, atol=1e-12)
    assert np.allclose(core.angle_between(a, -b), ang, atol=1e-12)       # q and −q
    assert np.all(core.angle_between(a, -a) < 1e-15)
    tiny = core.multiply(a[0], core.from_axis_angle([0, 0, 1], 1e-10))
    assert core.angle_between(a[0], tiny) == pytest.approx(1e-10, rel=1e-5)


def test_make_continuous_flips_only_signs(rng):
    q = random_unit(rng, 3, 50)
    c = core.make_continuous(q)
    assert np.all(np.einsum("...i,...i->...", c[:, 1:], c[:, :-1]) >= 0)
    assert np.all(same_rotation(c, q, 0))
    assert np.array_equal(c[:, 0], q[:, 0])


@given(quats(), st.floats(1e-3, 1e3), st.tuples(*[st.floats(0.05, 20)] * 3))
def test_from_matrix_reads_the_rotation_of_scaled_matrices(q, s, cols):
    # matrix_world.to_3x3() of a scaled object: R·diag(sx, sy, sz), uniformly or per column.
    r = core.to_matrix(q)
    for m in (s * r, r * np.array(cols)):
        assert same_rotation(core.from_matrix(m), core.normalize(q), 1e-9)


def test_from_matrix_with_shear_uses_the_normalized_columns(rng):
    # Independent oracle: the normalized columns of a sheared matrix, read with the w-pivot
    # formula where Blender's pivot rule picks it (n22 ≥ 0, n00 ≥ −n11; the mathutils
    # test covers the other pivots).
    for q in random_unit(rng, 50):
        q = np.where(q[:1] < 0, -q, q)
        m = core.to_matrix(q) @ np.array([[1, 0.2, -0.1], [0, 1, 0.15], [0, 0, 1]]) * 3.0
        n = m / np.linalg.norm(m, axis=0)
        if n[2, 2] < 0 or n[0, 0] < -n[1, 1]:
            continue
        w = 0.5 * np.sqrt(1 + np.trace(n))
        ref = np.array([w, (n[2, 1] - n[1, 2]) / (4 * w), (n[0, 2] - n[2, 0]) / (4 * w), (n[1, 0] - n[0, 1]) / (4 * w)])
        assert same_rotation(core.from_matrix(m), ref / np.linalg.norm(ref), 1e-12)


@pytest.mark.parametrize("m", [np.diag([1.0, 1.0, -1.0]), -np.eye(3) * 2, np.diag([1.0, 0.0, 1.0])])
def test_from_matrix_refuses_reflections_and_singular_matrices(m):
    with pytest.raises(ValueError, match="determinant .* positive determinant"):
        core.from_matrix(m)
    with pytest.raises(ValueError, match=r"m\[1\] has determinant"):
        core.from_matrix(np.stack([np.eye(3), m]))
