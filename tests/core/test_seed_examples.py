"""The worked examples of Lust 2001 (../shared/seed/), with its slips corrected."""

import numpy as np
import pytest

from addon import core

I, J, K, ONE = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3], np.eye(4)[0]


def test_addition_is_componentwise():
    # §2.2: [1,(2,3,4)] + [2,(4,6,8)] = [3,(6,9,12)]; quaternions are plain arrays.
    assert np.array_equal(np.array([1, 2, 3, 4.]) + np.array([2, 4, 6, 8.]), [3, 6, 9, 12])


def test_product_example_corrected():
    # The seed prints [1,(1,1,0)]: its expansion drops the j·1 and k·1 terms. Its own
    # formula [w1w2 − v1·v2, v1×v2 + w1 v2 + w2 v1] gives (1, (1, 2, 0)).
    assert np.array_equal(core.multiply([1, 0, 1, 1], [1, 1, 0, 0]), [1, 1, 2, 0])


def test_product_matches_the_seeds_formula(rng):
    a, b = rng.normal(size=(2, 50, 4))
    w1, v1, w2, v2 = a[:, 0], a[:, 1:], b[:, 0], b[:, 1:]
    expected = np.concatenate([(w1 * w2 - np.einsum("ij,ij->i", v1, v2))[:, None],
                               np.cross(v1, v2) + w1[:, None] * v2 + w2[:, None] * v1], axis=1)
    assert np.allclose(core.multiply(a, b), expected, atol=1e-14)


def test_imaginary_units():
    # §2.1: ij = k, jk = i, ki = j, ji = −k, i² = j² = k² = −1
    assert np.array_equal(core.multiply(I, J), K)
    assert np.array_equal(core.multiply(J, K), I)
    assert np.array_equal(core.multiply(K, I), J)
    assert np.array_equal(core.multiply(J, I), -K)
    for u in (I, J, K):
        assert np.array_equal(core.multiply(u, u), -ONE)


def test_rotation_example_60_degrees_clockwise_about_z():
    # §3: q = [cos 30°, (0, 0, −1) sin 30°] turns (1, 2, 0) by 60° clockwise about z.
    # The seed rounds y to 0.14; it is 1 − √3/2 ≈ 0.134.
    q = np.array([np.cos(np.radians(30)), 0, 0, -0.5])
    p = np.array([0, 1, 2, 0.])
    qpq = core.multiply(core.multiply(q, p), core.conjugate(q))
    expected = [0.5 + np.sqrt(3), 1 - np.sqrt(3) / 2, 0]
    assert qpq[0] == pytest.approx(0, abs=1e-15)          # w stays 0
    assert np.allclose(qpq[1:], expected, atol=1e-15)
    assert np.allclose(core.rotate(q, [1, 2, 0]), expected, atol=1e-15)
    assert np.allclose(core.rotate(core.from_axis_angle([0, 0, 1], -np.pi / 3), [1, 2, 0]),
                       expected, atol=1e-15)
    assert np.linalg.norm(expected) == pytest.approx(np.sqrt(5))   # length kept


def test_ijk_and_jik_are_both_the_identity_rotation():
    # §3.1: i·j·k = −1 and j·i·k = +1; both are the null rotation.
    ijk = core.multiply(core.multiply(I, J), K)
    jik = core.multiply(core.multiply(J, I), K)
    assert np.array_equal(ijk, -ONE) and np.array_equal(jik, ONE)
    v = np.array([0.3, -1.2, 2.0])
    assert np.allclose(core.rotate(ijk, v), v) and np.allclose(core.rotate(jik, v), v)
    assert core.angle_between(ijk, jik) == 0.0


def test_concatenation_q2_q1_applies_q1_first(rng):
    q1, q2 = rng.normal(size=(2, 4))
    v = rng.normal(size=3)
    assert np.allclose(core.rotate(core.multiply(q2, q1), v),
                       core.rotate(q2, core.rotate(q1, v)), atol=1e-12)
    # and the matrices compose the same way: M(q2 q1) = M(q2) M(q1)
    assert np.allclose(core.to_matrix(core.multiply(q2, q1)),
                       core.to_matrix(q2) @ core.to_matrix(q1), atol=1e-12)


@pytest.mark.parametrize("x", [0.0, 0.25, 0.5, 2.0, 3.0, -1.0])
def test_power_turns_x_times_as_far(x):
    # §3.2: q^x rotates x times as far as q.
    q = core.from_axis_angle([1, 2, 2], np.radians(40))
    axis, angle = core.to_axis_angle(core.power(q, x))
    assert core.angle_between(core.power(q, x), core.from_axis_angle([1, 2, 2], np.radians(40) * x)) < 1e-12
    if x != 0:
        assert angle == pytest.approx(abs(x) * np.radians(40), abs=1e-12)


def test_polar_form_corrected():
    # §2.3: a unit quaternion is [cos θ, n sin θ] because w² = 1 − ‖v‖² (the seed's
    # proof writes w² = ‖v‖² − 1). exp of the pure quaternion [0, nθ] builds it.
    n = np.array([2, -1, 2.]) / 3
    theta = 0.7
    q = core.exp(np.concatenate([[0], n * theta]))
    assert np.allclose(q, np.concatenate([[np.cos(theta)], n * np.sin(theta)]), atol=1e-15)
    assert q[0] ** 2 == pytest.approx(1 - np.dot(q[1:], q[1:]))
    assert np.allclose(core.log(q), np.concatenate([[0], n * theta]), atol=1e-15)


def test_rotation_matrix_of_section_3_3():
    w, x, y, z = core.normalize([0.9, 0.1, -0.3, 0.2])
    expected = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    assert np.allclose(core.to_matrix([w, x, y, z]), expected, atol=1e-15)


def test_inverse_and_conjugate_definitions():
    q = np.array([1, 2, 3, 4.])
    assert np.array_equal(core.conjugate(q), [1, -2, -3, -4])
    assert core.norm(q) == pytest.approx(np.sqrt(30))
    assert np.allclose(core.multiply(q, core.inverse(q)), ONE, atol=1e-15)
    u = core.normalize(q)
    assert np.allclose(core.inverse(u), core.conjugate(u), atol=1e-15)
