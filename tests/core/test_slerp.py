"""SLERP: scipy as oracle, exactness, degenerate inputs, invariances, piecewise sampling."""

import numpy as np
import pytest
from hypothesis import assume, given, strategies as st
from scipy.spatial.transform import Rotation, Slerp

from addon import core
from conftest import quats, random_unit, same_rotation


def test_matches_scipy_slerp(rng):
    q0, q1 = random_unit(rng, 2, 200)
    t = rng.uniform(0, 1, 200)
    ours = core.slerp(q0, q1, t)
    for i in range(0, 200, 20):
        s = Slerp([0, 1], Rotation.from_quat(np.stack([q0[i], q1[i]])[:, [1, 2, 3, 0]]))
        ref = s([t[i]]).as_quat()[0, [3, 0, 1, 2]]
        assert same_rotation(ours[i], ref, 1e-12)


@given(quats(), quats())
def test_exact_at_the_ends_and_unit_between(a, b):
    a_u, b_u = core.normalize(a), core.normalize(b)
    b_near = np.where(np.dot(a_u, b_u) < 0, -b_u, b_u)
    assert np.array_equal(core.slerp(a, b, 0.0), a_u)
    assert np.array_equal(core.slerp(a, b, 1.0), b_near)
    mid = core.slerp(a, b, np.linspace(0, 1, 11))
    assert np.allclose(np.linalg.norm(mid, axis=-1), 1, atol=1e-14)


@given(quats(), quats(), quats(), st.floats(0, 1))
def test_rotation_invariance(r, a, b, t):
    # At exactly 180° (dot = 0) two arcs are equally short and rounding picks one.
    assume(abs(core.dot(core.normalize(a), core.normalize(b))) > 1e-6)
    # R·slerp(a, b, t) = slerp(R·a, R·b, t), and on the right as well.
    lhs = core.multiply(core.normalize(r), core.slerp(a, b, t))
    assert same_rotation(lhs, core.slerp(core.multiply(r, a), core.multiply(r, b), t), 1e-10)
    rhs = core.multiply(core.slerp(a, b, t), core.normalize(r))
    assert same_rotation(rhs, core.slerp(core.multiply(a, r), core.multiply(b, r), t), 1e-10)


@pytest.mark.parametrize("delta", [0.0, 1e-15, 1e-12, 1e-8, 1e-4])
def test_identical_and_nearly_identical_keys(delta):
    q0 = core.normalize([0.3, -0.2, 0.9, 0.1])
    q1 = core.multiply(q0, core.from_axis_angle([0, 1, 0], delta))
    t = np.linspace(0, 1, 9)
    out = core.slerp(q0, q1, t)
    assert np.isfinite(out).all()
    assert np.allclose(core.angle_between(q0, out), t * delta, atol=1e-15)


def test_opposite_keys():
    q0 = core.normalize([0.3, -0.2, 0.9, 0.1])
    # −q0 is the same rotation: the short path stays put
    assert same_rotation(core.slerp(q0, -q0, np.linspace(0, 1, 5)), q0, 1e-15).all()
    # a 180° turn (dot = 0) is well defined and passes 90° at the middle
    q1 = core.multiply(q0, core.from_axis_angle([1, 0, 0], np.pi))
    mid = core.slerp(q0, q1, 0.5)
    assert np.isfinite(mid).all() and core.angle_between(q0, mid) == pytest.approx(np.pi / 2)


def test_extrapolation_stays_on_the_great_circle():
    q0 = np.array([1.0, 0, 0, 0])
    q1 = core.from_axis_angle([0, 0, 1], np.radians(30))
    for t in (-1.0, 1.5, 2.0, 3.0):
        assert same_rotation(core.slerp(q0, q1, t), core.from_axis_angle([0, 0, 1], np.radians(30 * t)), 1e-14)


def test_piecewise_slerp_has_constant_speed_inside_segments(rng):
    keys = random_unit(rng, 5)
    kt = np.array([0.0, 7.0, 10.0, 30.0, 31.0])
    for i in range(4):
        t = np.linspace(kt[i], kt[i + 1], 50)
        q = core.sample(keys, kt, t, "SLERP")
        steps = core.angle_between(q[:-1], q[1:])
        assert np.allclose(steps, steps.mean(), atol=1e-12)


def test_sample_reproduces_keys_and_holds_ends(rng):
    keys = random_unit(rng, 6) * rng.uniform(0.1, 10, (6, 1))     # any scale
    kt = np.array([-3.0, 0.0, 1.0, 12.0, 13.0, 40.0])
    for method in core.METHODS:
        at_keys = core.sample(keys, kt, kt, method)
        ref = core.make_continuous(core.normalize(keys))
        ref = ref * np.sign(ref[0, 0])
        assert np.array_equal(at_keys, ref)
        outside = core.sample(keys, kt, [-100.0, -3.5, 40.5, 1e6], method)
        assert np.array_equal(outside, ref[[0, 0, -1, -1]])


def test_sample_output_is_unit_and_sign_continuous(rng):
    keys = random_unit(rng, 12)
    kt = np.cumsum(rng.uniform(0.5, 20, 12))
    t = np.linspace(kt[0] - 5, kt[-1] + 5, 5000)
    for method in core.METHODS:
        q = core.sample(keys, kt, t, method)
        assert q.shape == (5000, 4)
        assert np.allclose(np.linalg.norm(q, axis=1), 1, atol=1e-14)
        assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) > 0)


def test_negating_any_key_changes_nothing(rng):
    keys = random_unit(rng, 7)
    kt = np.arange(7) * 5.0
    t = np.linspace(0, 30, 301)
    for method in core.METHODS:
        base = core.sample(keys, kt, t, method)
        for i in range(7):
            flipped = keys.copy()
            flipped[i] *= -1
            assert np.allclose(core.sample(flipped, kt, t, method), base, atol=1e-15)
        assert np.allclose(core.sample(-keys, kt, t, method), base, atol=1e-15)


def test_one_key_is_a_constant_hold():
    for method in core.METHODS:
        out = core.sample([[0, 0, 2, 0]], [5.0], np.linspace(0, 10, 7), method)
        assert np.array_equal(out, np.tile([0, 0, 1.0, 0], (7, 1)))


def test_unsorted_and_shaped_times_equal_sorted(rng):
    keys = random_unit(rng, 9)
    kt = np.cumsum(rng.uniform(1, 9, 9))
    t = rng.uniform(kt[0] - 2, kt[-1] + 2, 999)
    for method in core.METHODS:
        sorted_out = core.sample(keys, kt, np.sort(t), method)
        out = core.sample(keys, kt, t, method)
        assert np.allclose(out[np.argsort(t)], sorted_out, atol=1e-15)
        assert core.sample(keys, kt, t.reshape(27, 37), method).shape == (27, 37, 4)


def test_large_inputs_cross_chunk_boundaries(rng):
    # More samples than one kernel chunk, segments straddling chunk edges.
    keys = random_unit(rng, 40)
    kt = np.cumsum(rng.uniform(1, 50, 40))
    t = np.linspace(kt[0], kt[-1], 70_001)
    q = core.sample(keys, kt, t, "SLERP")
    seg = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, 38)
    ck = core.make_continuous(core.normalize(keys))
    ref = core.slerp(ck[seg], ck[seg + 1], (t - kt[seg]) / (kt[seg + 1] - kt[seg]))
    assert same_rotation(q, ref, 1e-12).all()
