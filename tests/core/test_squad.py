"""SQUAD: Shoemake's formula and numpy-quaternion as oracles at uniform timing, great circles,
C1 in time, and what Clamp Overshoot changes."""

import numpy as np
import pytest
import quaternion
from hypothesis import given, strategies as st

from addon import core
from addon.core.squad import knot_velocities
from conftest import random_unit, same_rotation
from flight_helpers import body_velocity, knot_jumps, turn


def smooth_flight(rng, K):
    """Keys 20-30° apart about a slowly drifting axis (where Shoemake's tangents need no limit)."""
    i = np.arange(K - 1)
    axes = np.stack([np.ones(K - 1), 0.4 * np.sin(i / 3.0), 0.4 * np.cos(i / 4.0)], -1)
    return turn(list(zip(axes, rng.uniform(20, 30, K - 1))))


def test_matches_numpy_quaternion_at_uniform_timing(rng):
    keys = smooth_flight(rng, 12)
    kt = np.arange(len(keys)) * 8.0
    t = np.linspace(kt[0], kt[-1], 2001)
    ref = quaternion.as_float_array(quaternion.squad(quaternion.as_quat_array(keys), kt, t))
    assert same_rotation(core.squad(keys, kt, t), ref, 1e-12).all()
    assert same_rotation(core.sample(keys, kt, t, "SQUAD"), ref, 1e-12).all()


@pytest.mark.parametrize("uneven", [False, True])
def test_equals_slerp_on_a_great_circle_at_constant_speed(uneven):
    # Keys on one great circle, angle proportional to time: SQUAD is SLERP.
    kt = np.array([0.0, 3.0, 13.0, 14.0, 30.0]) if uneven else np.arange(5) * 10.0
    axis = np.array([0.2, -1.0, 0.5])
    keys = core.from_axis_angle(axis, np.radians(4.0) * kt)
    t = np.linspace(kt[0], kt[-1], 997)
    assert same_rotation(core.sample(keys, kt, t, "SQUAD"), core.sample(keys, kt, t, "SLERP"), 1e-12).all()


def test_two_keys_is_slerp(rng):
    keys = random_unit(rng, 2)
    t = np.linspace(0, 9, 50)
    assert same_rotation(core.sample(keys, [0, 9], t, "SQUAD"), core.sample(keys, [0, 9], t, "SLERP"), 1e-12).all()


def test_c1_uniform_and_the_check_can_fail(rng):
    keys = smooth_flight(rng, 8)
    kt = np.arange(8) * 10.0
    jumps, speeds = knot_jumps(keys, kt, "SQUAD")
    assert np.all(jumps <= 1e-4 * speeds.max())
    slerp_jumps, _ = knot_jumps(keys, kt, "SLERP")             # SLERP is only C0
    assert slerp_jumps.min() > 100 * jumps.max()


@given(st.lists(st.floats(0.5, 30), min_size=3, max_size=9), st.integers(0, 2**32 - 1))
def test_c1_at_every_knot_for_any_timing(steps, seed):
    rng = np.random.default_rng(seed)
    keys = random_unit(rng, len(steps) + 1)
    kt = np.concatenate([[0.0], np.cumsum(steps)])
    jumps, speeds = knot_jumps(keys, kt, "SQUAD")
    assert np.all(jumps <= 1e-4 * max(speeds.max(), 1e-3))


def chord_progress(keys, kt, n=400, clamp=True):
    """Min over segments of ω(t)·L̂_i / |ω̄_i|: negative means the curve turns back."""
    ck = core.make_continuous(core.normalize(keys))
    L, _ = knot_velocities(ck, kt, clamp)
    worst = np.inf
    for i in range(len(kt) - 1):
        t = np.linspace(kt[i], kt[i + 1], n)
        q = core.sample(keys, kt, t, "SQUAD", clamp=clamp)
        dt = t[1] - t[0]
        # body velocity relative to the chord's frame: express in q_i's frame
        w = body_velocity(q[:-1], q[1:], dt)
        w_in_qi = core.rotate(core.multiply(core.conjugate(ck[i]), q[:-1]), w)
        axis = L[i] / np.linalg.norm(L[i])
        mean_speed = 2 * np.linalg.norm(L[i]) / (kt[i + 1] - kt[i])
        worst = min(worst, float((w_in_qi @ axis).min() / mean_speed))
    return worst


@pytest.mark.parametrize("tilt", [0.0, 0.3, 1.0])
def test_no_loops_when_intervals_differ_tenfold(tilt):
    # 1-frame intervals holding 60°+ turns next to 10- and 19-frame intervals.
    keys = turn([([0, 0, 1], 70), ([tilt, 0, 1], 15), ([0, tilt, 1], 65), ([tilt, tilt, 1], 20)])
    kt = np.array([0.0, 1.0, 11.0, 12.0, 31.0])
    for clamp in (False, True):
        jumps, speeds = knot_jumps(keys, kt, "SQUAD", clamp=clamp)
        assert np.all(jumps <= 1e-4 * speeds.max())               # C1 either way
    assert chord_progress(keys, kt, clamp=True) > -1e-6           # clamped: never turns back
    assert chord_progress(keys, kt, clamp=False) < -0.05          # Shoemake's tangent loops here


def test_limits_leave_evenly_spaced_shoemake_keys_alone(rng):
    keys = smooth_flight(rng, 10)
    kt = np.arange(10) * 5.0
    ck = core.make_continuous(keys)
    L, omega = knot_velocities(ck, kt, clamp=True)
    assert np.allclose(omega[1:-1], (L[:-1] + L[1:]) / 10.0, atol=1e-15)


def test_reversal_stops_at_the_key():
    # Pan right 60° then back left 50°: no overshoot past the turning key.
    keys = turn([([0, 0, 1], 60), ([0, 0, 1], -50)])
    kt = np.array([0.0, 10.0, 20.0])
    _, omega = knot_velocities(core.make_continuous(keys), kt, clamp=True)
    assert np.allclose(omega[1], 0.0)
    t = np.linspace(0, 20, 2001)
    angle = core.angle_between(keys[0], core.sample(keys, kt, t, "SQUAD", clamp=True))
    assert angle.max() <= np.radians(60) + 1e-9
    # Shoemake's SQUAD (the default) swings past the turning key, as Auto handles do.
    assert core.angle_between(keys[0], core.sample(keys, kt, t, "SQUAD")).max() > np.radians(60.03)


@pytest.mark.parametrize("scale", [1e-6, 1e-3, 1.0])
def test_tiny_turns_and_long_flights_stay_finite(scale, rng):
    keys = turn([([1, 0, 0], 30 * scale), ([0, 1, 0], 30 * scale), ([0, 0, 1], 30 * scale)])
    kt = np.array([0.0, 1e4, 2e4, 2.5e4])
    q = core.sample(keys, kt, np.linspace(0, 2.5e4, 1001), "SQUAD")
    assert np.isfinite(q).all() and np.allclose(np.linalg.norm(q, axis=1), 1, atol=1e-14)
    assert core.angle_between(q[0], q[-1]) == pytest.approx(core.angle_between(keys[0], keys[-1]), abs=1e-12)


def chain(rng, K, max_step):
    """Camera keys: a chain of turns about random axes, each up to ``max_step`` rad."""
    q = [np.array([1.0, 0, 0, 0])]
    for _ in range(K - 1):
        q.append(core.multiply(q[-1], core.from_axis_angle(rng.normal(size=3), rng.uniform(0, max_step))))
    return np.array(q)


def shoemake(keys, kt, t):
    """Classic SQUAD from its formula (Shoemake 1987), in numpy-quaternion's algebra:
    s_i = q_i exp(−(log(q_i⁻¹q_{i+1}) + log(q_i⁻¹q_{i−1}))/4), s = q at the ends, and
    squad = slerp(slerp(q_i, q_{i+1}, u), slerp(s_i, s_{i+1}, u), 2u(1−u)), slerp(a, b, x) = a(a⁻¹b)^x."""
    Q = quaternion.as_quat_array(core.make_continuous(keys))
    s = [Q[0]] + [Q[i] * np.exp(-(np.log(Q[i].inverse() * Q[i + 1]) + np.log(Q[i].inverse() * Q[i - 1])) / 4)
                  for i in range(1, len(Q) - 1)] + [Q[-1]]
    i = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, len(Q) - 2)
    u = (t - kt[i]) / (kt[i + 1] - kt[i])
    out = []
    for ii, uu in zip(i, u):
        a = Q[ii] * (Q[ii].inverse() * Q[ii + 1]) ** uu
        b = s[ii] * (s[ii].inverse() * s[ii + 1]) ** uu
        out.append(a * (a.inverse() * b) ** (2 * uu * (1 - uu)))
    return quaternion.as_float_array(np.array(out))


def test_shoemake_squad_on_even_keys_whatever_the_chords(rng):
    # Random camera keys with steps up to 0.8 rad, where the clamped variant departs by
    # degrees: the default is Shoemake's SQUAD, and numpy-quaternion's squad agrees too.
    departs = []
    for _ in range(12):
        keys = chain(rng, 10, 0.8)
        kt = np.arange(10) * 12.0
        t = np.linspace(kt[0], kt[-1], 541)
        ours = core.squad(keys, kt, t)
        assert same_rotation(ours, shoemake(keys, kt, t), 1e-12).all()
        npq = quaternion.as_float_array(quaternion.squad(quaternion.as_quat_array(core.make_continuous(keys)), kt, t))
        assert same_rotation(ours, npq, 1e-12).all()
        assert same_rotation(core.sample(keys, kt, t, "SQUAD", clamp=False), ours, 0).all()
        departs.append(np.degrees(core.angle_between(core.squad(keys, kt, t, clamp=True), ours)).max())
    assert max(departs) > 1.0                 # the option changes something on these keys


def test_clamp_keeps_key_poses_and_c1_on_uneven_spacing(rng):
    keys = chain(rng, 8, 0.8)
    kt = np.cumsum([0, 1, 19, 3, 12, 1, 7, 30.0])
    for clamp in (False, True):
        assert same_rotation(core.sample(keys, kt, kt, "SQUAD", clamp=clamp), core.make_continuous(keys), 1e-12).all()
        jumps, speeds = knot_jumps(keys, kt, "SQUAD", clamp=clamp)
        assert np.all(jumps <= 1e-4 * speeds.max())
