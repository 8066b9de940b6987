"""dq/dt and angular velocity of SLERP and SQUAD: finite differences, scipy's RotationSpline,
one-sided derivatives at keys, holds outside the key range."""

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.spatial.transform import Rotation, RotationSpline

from addon import core
from addon.core.derivatives import derivative, angular_velocity, sample_with_derivative
from conftest import random_unit
from flight_helpers import body_velocity


def central_difference(keys, kt, t, method, clamp, e=1e-5):
    """Fourth-order central difference of the sampled curve (the test's own oracle)."""
    f = lambda s: core.sample(keys, kt, s, method, clamp)
    return (8 * (f(t + e) - f(t - e)) - (f(t + 2 * e) - f(t - 2 * e))) / (12 * e)


@pytest.mark.parametrize("method,clamp", [("SLERP", False), ("SQUAD", False), ("SQUAD", True)])
@given(st.lists(st.floats(0.5, 30), min_size=1, max_size=8), st.integers(0, 2**32 - 1))
def test_dq_dt_matches_finite_differences(method, clamp, steps, seed):
    rng = np.random.default_rng(seed)
    keys = random_unit(rng, len(steps) + 1)
    kt = np.concatenate([[0.0], np.cumsum(steps)])
    # times away from the keys (where SLERP has a corner) by more than the stencil
    t = rng.uniform(kt[0], kt[-1], 64)
    t = t[np.abs(t[:, None] - kt[None]).min(1) > 1e-3]
    dq = derivative(keys, kt, t, method, clamp)
    fd = central_difference(keys, kt, t, method, clamp)
    assert np.abs(dq - fd).max() <= 1e-7 * max(1.0, np.abs(fd).max())
    q = core.sample(keys, kt, t, method, clamp)
    assert np.abs(np.einsum("ij,ij->i", q, dq)).max() < 1e-12 * max(1.0, np.abs(dq).max())   # tangent


def test_body_rate_matches_scipy_rotation_spline_on_a_constant_turn(rng):
    # A constant-speed turn about a fixed body axis from any start, on uneven key times:
    # RotationSpline, SLERP and SQUAD all define this same curve.
    kt = np.array([0.0, 2.0, 9.0, 10.0, 25.0])
    axis = np.array([0.3, -0.8, 0.5]) / np.linalg.norm([0.3, -0.8, 0.5])
    q0 = random_unit(rng)
    keys = core.multiply(q0, core.from_axis_angle(axis, np.radians(3.0) * kt))
    spline = RotationSpline(kt, Rotation.from_quat(keys[:, [1, 2, 3, 0]]))
    t = np.linspace(kt[0], kt[-1], 301)[1:-1]
    rate = spline(t, 1)                                   # body axes, rad per frame
    assert np.allclose(rate, np.radians(3.0) * axis, atol=1e-10)
    for method in core.METHODS:
        assert np.allclose(angular_velocity(keys, kt, t, method, body=True), rate, atol=1e-10)
        world = core.rotate(core.sample(keys, kt, t, method), rate)
        assert np.allclose(angular_velocity(keys, kt, t, method), world, atol=1e-10)


def test_angular_velocity_matches_differences_of_samples(rng):
    keys = random_unit(rng, 6)
    kt = np.array([0.0, 4.0, 5.0, 17.0, 30.0, 31.0])
    t = np.linspace(0.1, 30.9, 97)
    e = 1e-6
    fd = body_velocity(core.squad(keys, kt, t - e), core.squad(keys, kt, t + e), 2 * e)
    assert np.allclose(angular_velocity(keys, kt, t, body=True), fd, atol=1e-7)


def test_one_sided_derivatives_at_keys(rng):
    keys = random_unit(rng, 5)
    kt = np.array([0.0, 3.0, 10.0, 12.0, 20.0])
    e = 1e-7
    for method in core.METHODS:
        right = derivative(keys, kt, kt, method, side="right")
        left = derivative(keys, kt, kt, method, side="left")
        fr = (core.sample(keys, kt, kt + e, method) - core.sample(keys, kt, kt, method)) / e
        fl = (core.sample(keys, kt, kt, method) - core.sample(keys, kt, kt - e, method)) / e
        # inward at the end keys, whichever side is asked for
        assert np.allclose(right[:-1], fr[:-1], atol=1e-5) and np.allclose(left[1:], fl[1:], atol=1e-5)
        assert np.allclose(left[0], right[0]) and np.allclose(right[-1], left[-1])
        jump = np.abs(right[1:-1] - left[1:-1]).max()
        assert (jump < 1e-12) if method == "SQUAD" else (jump > 1e-3)   # C1 against C0


def test_end_keys_where_the_controls_meet_the_keys(rng):
    # At the first and last key A(u) meets B(u): the series branch near θ = 0.
    keys = random_unit(rng, 4)
    kt = np.array([0.0, 10.0, 20.0, 30.0])
    t = np.array([0.0, 1e-9, 1e-6, 1e-3, 1e-2, 30 - 1e-3, 30 - 1e-9, 30.0])
    dq = derivative(keys, kt, t)
    fd = central_difference(keys, kt, t[3:6], "SQUAD", False, e=2e-4)
    assert np.isfinite(dq).all()
    assert np.allclose(dq[3:6], fd, atol=1e-8)
    # smooth through the series branch: Lipschitz in t (no blow-up as θ → 0)
    assert np.all(np.abs(dq[1:4] - dq[0]).max(1) <= 0.1 * t[1:4])
    assert np.all(np.abs(dq[5:7] - dq[7]).max(1) <= 0.1 * (30 - t[5:7]))


def test_holds_outside_and_shapes(rng):
    keys = random_unit(rng, 3)
    kt = [0.0, 5.0, 9.0]
    t = np.array([[-2.0, 4.0], [9.5, 100.0]])
    dq = derivative(keys, kt, t)
    assert dq.shape == (2, 2, 4) and angular_velocity(keys, kt, t).shape == (2, 2, 3)
    assert np.all(dq[0, 0] == 0) and np.all(dq[1] == 0) and np.abs(dq[0, 1]).max() > 0
    assert np.all(derivative(keys[:1], [3.0], [1.0, 3.0, 5.0]) == 0)
    with pytest.raises(ValueError, match="side"):
        derivative(keys, kt, [1.0], side="middle")


def test_values_of_the_one_pass_equal_sample_near_the_end_keys(rng):
    # sample_with_derivative gives the curve too; near the end keys the outer SLERP's
    # weights come from their series, which must be as exact as sample's formula.
    keys = random_unit(rng, 5)
    kt = np.array([0.0, 10.0, 20.0, 30.0, 40.0])
    t = np.concatenate([np.geomspace(1e-9, 1.0, 60), 40 - np.geomspace(1e-9, 1.0, 60), np.linspace(0, 40, 81)])
    for method in core.METHODS:
        q, dq = sample_with_derivative(keys, kt, t, method)
        assert np.abs(q - core.sample(keys, kt, t, method)).max() < 1e-14
        assert np.allclose(dq, derivative(keys, kt, t, method), rtol=0, atol=0)
