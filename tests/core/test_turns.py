"""Turns past half a turn (addon.core.turns): SLERP, SQUAD, derivatives and timing follow
each segment's measured turn. Oracles: scipy's rotation-vector integration of the turn,
finite differences, and the code's own results without turns (segments under 180°)."""

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.spatial.transform import Rotation

from addon import core
from addon.core.derivatives import sample_with_derivative
from addon.core.metrics import flight_metrics, key_probe_times
from addon.core.timing import constant_speed_times
from addon.core.turns import nearest_log
from conftest import random_unit, same_rotation

AXIS = np.array([0.3, -0.2, 1.0]) / np.linalg.norm([0.3, -0.2, 1.0])


def _wxyz(r):
    return r.as_quat()[..., [3, 0, 1, 2]]


def _spin_keys(base, degrees):
    """Keys turning about the world axis AXIS from ``base`` by each of ``degrees``, and the body-frame
    turn of every segment (what Capture stores)."""
    b = Rotation.from_quat(base[[1, 2, 3, 0]])
    rots = [Rotation.from_rotvec(AXIS * np.radians(d)) * b for d in degrees]
    keys = np.array([_wxyz(r) for r in rots])
    turns = np.array([r0.inv().apply(AXIS) * np.radians(d1 - d0)
                      for r0, d0, d1 in zip(rots, degrees[:-1], degrees[1:])])
    return keys, turns


def _signed_steps(q, axis=AXIS):
    """Degrees turned about the world ``axis`` from sample to sample (the test's own numpy)."""
    r = core.multiply(q[1:], core.conjugate(q[:-1]))
    r = np.where(r[:, :1] < 0, -r, r)
    return np.degrees(2 * np.arctan2(r[:, 1:] @ axis, r[:, 0]))


@pytest.mark.parametrize("degrees", [(0, 360), (0, 720), (0, -214), (0, 360, 720), (10, 224, 260), (0, 540, 560)])
def test_slerp_follows_the_turn_as_scipy_integrates_it(rng, degrees):
    base = random_unit(rng)
    keys, turns = _spin_keys(base, np.array(degrees, float))
    kt = np.arange(len(degrees)) * 24.0 + 1
    t = np.linspace(kt[0], kt[-1], 481)
    ours = core.sample(keys, kt, t, "SLERP", turns=turns)
    # the oracle: base turned about the axis by the angle reached at t (linear in each segment)
    angle = np.interp(t, kt, degrees)
    ref = _wxyz(Rotation.from_rotvec(np.outer(np.radians(angle), AXIS)) * Rotation.from_quat(base[[1, 2, 3, 0]]))
    assert same_rotation(ours, ref, 1e-9).all()
    assert np.all(np.sum(ours[1:] * ours[:-1], axis=1) > 0)          # sign-continuous
    assert np.sum(_signed_steps(ours)) == pytest.approx(degrees[-1] - degrees[0], abs=1e-6)


@pytest.mark.parametrize("method", ["SLERP", "SQUAD"])
def test_key_poses_kept_and_direction_at_every_sample(rng, method):
    keys, turns = _spin_keys(random_unit(rng), np.array([0.0, 214.0, 250.0, 610.0]))
    kt = np.array([1.0, 25.0, 37.0, 85.0])
    t = np.linspace(1, 85, 841)
    q = core.sample(keys, kt, t, method, turns=turns)
    for k, f in zip(keys, kt):
        assert same_rotation(q[np.argmin(np.abs(t - f))], k, 1e-9).all()
    steps = _signed_steps(q)
    assert steps.min() > 0
    between = [steps[(t[:-1] >= a) & (t[:-1] < b)].sum() for a, b in zip(kt[:-1], kt[1:])]
    assert np.allclose(between, [214, 36, 360], atol=1e-6)


def test_squad_of_even_spin_keys_is_the_constant_spin(rng):
    # Shoemake's tangents of evenly spaced keys 0°, 360°, 720°, 1080° on one axis: the controls are
    # the keys themselves (the chords are equal), so SQUAD is the steady spin
    keys, turns = _spin_keys(random_unit(rng), np.array([0.0, 360.0, 720.0, 1080.0]))
    t = np.linspace(0, 3, 301)
    a = core.sample(keys, [0, 1, 2, 3], t, "SQUAD", turns=turns)
    assert same_rotation(a, core.sample(keys, [0, 1, 2, 3], t, "SLERP", turns=turns), 1e-9).all()
    assert np.allclose(_signed_steps(a), 3.6, atol=1e-9)


@pytest.mark.parametrize("method", ["SLERP", "SQUAD"])
@pytest.mark.parametrize("clamp", [False, True])
def test_derivative_is_the_curves_own_on_long_turns(rng, method, clamp):
    keys, turns = _spin_keys(random_unit(rng), np.array([0.0, 20.0, 400.0, 430.0]))
    keys = core.multiply(keys, core.from_axis_angle([1.0, 0, 0], np.radians([0, 10, -15, 5])))   # off-axis too
    turns[1] = turns[1] * 1.0
    kt = np.array([0.0, 7.0, 31.0, 40.0])
    t = np.linspace(0.01, 39.99, 997)
    t = t[np.min(np.abs(t[:, None] - kt[None, :]), axis=1) > 1e-3]
    q, d = sample_with_derivative(keys, kt, t, method, clamp, turns=turns)
    eps = 1e-6
    fd = (core.sample(keys, kt, t + eps, method, clamp, turns) - core.sample(keys, kt, t - eps, method, clamp, turns)) / (2 * eps)
    assert np.allclose(d, fd, atol=1e-6)
    assert np.allclose(q, core.sample(keys, kt, t, method, clamp, turns), atol=1e-12)


@given(st.integers(0, 2 ** 31), st.sampled_from(["SLERP", "SQUAD"]), st.booleans())
def test_turns_up_to_half_a_turn_change_nothing_bit_for_bit(seed, method, clamp):
    rng = np.random.default_rng(seed)
    keys = random_unit(rng, 5)
    kt = np.cumsum(rng.uniform(0.5, 20, 5))
    turns = rng.normal(size=(4, 3))
    turns *= rng.uniform(0, np.pi, (4, 1)) / np.linalg.norm(turns, axis=1, keepdims=True)
    t = np.linspace(kt[0] - 1, kt[-1] + 1, 301)
    assert np.array_equal(core.sample(keys, kt, t, method, clamp, turns), core.sample(keys, kt, t, method, clamp))
    a = sample_with_derivative(keys, kt, t, method, clamp, turns=turns)
    b = sample_with_derivative(keys, kt, t, method, clamp)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_negated_keys_and_float32_rounding_keep_the_winding(rng):
    keys, turns = _spin_keys(random_unit(rng), np.array([0.0, 360.0, 720.0]))
    t = np.linspace(1, 97, 385)
    ref = core.sample(keys, [1, 49, 97], t, "SQUAD", turns=turns)
    flipped = keys * np.array([[1], [-1], [1]])
    rounded = keys.astype(np.float32).astype(np.float64)
    for k in (flipped, rounded):
        got = core.sample(k, [1, 49, 97], t, "SQUAD", turns=turns.astype(np.float32))
        assert same_rotation(got, ref, 1e-5).all()
        assert np.sum(_signed_steps(got)) == pytest.approx(720, abs=1e-3)


def test_constant_speed_over_long_turns(rng):
    keys, turns = _spin_keys(random_unit(rng), np.array([0.0, 300.0, 330.0]))
    kt = np.array([1.0, 11.0, 49.0])                        # a fast long turn, then a slow short one
    frames = np.linspace(1, 49, 481)
    for method in ("SLERP", "SQUAD"):                     # SQUAD clamped: Shoemake's would swing back here
        ct = constant_speed_times(keys, kt, frames, method, clamp=True, turns=turns)
        q = core.sample(keys, kt, ct, method, clamp=True, turns=turns)
        steps = _signed_steps(q)
        assert steps.sum() == pytest.approx(330, abs=0.05)
        assert np.allclose(steps, 330 / 480, rtol=5e-3)       # the arc table is linear between its samples


def test_nearest_log_picks_the_revolution_and_direction():
    # a quarter turn about z, measured as 450° the same way, or 270° the other way
    r = core.from_axis_angle([0, 0, 1.0], np.pi / 2)
    z = np.array([0, 0, 1.0])
    assert np.allclose(nearest_log(r, z * np.radians(450) / 2, np.pi), z * np.radians(450) / 2)
    assert np.allclose(nearest_log(r, -z * np.radians(270) / 2, np.pi), -z * np.radians(270) / 2)
    assert np.allclose(nearest_log(-r, z * np.radians(100) / 2, np.pi), z * np.pi / 4)
    # the same pose (a full turn): the axis is the measured turn's
    assert np.allclose(nearest_log(np.array([1.0, 0, 0, 0]), z * np.pi, np.pi), z * np.pi)
    assert np.allclose(nearest_log(np.array([1.0, 0, 0, 0]), z * np.pi, 2 * np.pi), 0.0)


def test_metrics_measure_travel_against_the_users_turn(rng):
    keys, turns = _spin_keys(random_unit(rng), np.array([0.0, 360.0, 720.0]))
    t = core.sample_grid([1, 49, 97], 2)
    spin = core.sample(keys, [1, 49, 97], t, "SLERP", turns=turns)
    held = core.sample(keys, [1, 49, 97], t, "SLERP")                 # the short way: no turn at all
    probes = key_probe_times(np.array([1.0, 49, 97]))
    m = flight_metrics(spin, t, [1, 49, 97], key_probes=core.sample(keys, [1, 49, 97], probes, "SLERP", turns=turns),
                       key_turns_deg=[360, 360])
    assert m["user_turn_deg"] == pytest.approx(720) and m["travel_ratio"] == pytest.approx(1.0, abs=1e-9)
    h = flight_metrics(held, t, [1, 49, 97], key_probes=core.sample(keys, [1, 49, 97], probes, "SLERP"),
                       key_turns_deg=[360, 360])
    assert h["travelled_deg"] < 1e-3 and h["travel_ratio"] < 1e-5
    from addon.core.verdicts import verdict
    assert "turns 0° where the animation turns 720°" in verdict("Quaternion", h)


@given(st.integers(0, 2 ** 31), st.integers(0, 1), st.booleans())
def test_random_keys_wound_by_whole_turns_travel_that_far(seed, k, backwards):
    # the oracle: each segment's chord (axis n, angle c ≤ 180°, from scipy) wound k more times, or
    # the other way round (360°(k+1) − c about −n): SLERP travels exactly that, onward all the way
    rng = np.random.default_rng(seed)
    keys = random_unit(rng, 4)
    kt = np.cumsum(rng.uniform(1, 10, 4))
    rots = Rotation.from_quat(keys[:, [1, 2, 3, 0]])
    chord = (rots[:-1].inv() * rots[1:]).as_rotvec()                     # body axes, |c| ≤ π
    c = np.linalg.norm(chord, axis=1, keepdims=True)
    n = chord / c
    turn_angle = (2 * np.pi * (k + 1) - c) if backwards else (c + 2 * np.pi * k)
    turns = (-n if backwards else n) * turn_angle
    long = turn_angle[:, 0] > np.pi
    t = np.union1d(np.linspace(kt[0], kt[-1], 4001), kt)
    for method in ("SLERP", "SQUAD"):
        q = core.sample(keys, kt, t, method, turns=turns)
        assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0.99)            # continuous, small steps
        for f, key in zip(kt, keys):
            assert same_rotation(q[np.argmin(np.abs(t - f))], key, 1e-9).all()
    q = core.sample(keys, kt, t, "SLERP", turns=turns)
    steps = np.degrees(core.angle_between(q[1:], q[:-1]))
    for i in range(3):
        span = (t[:-1] >= kt[i]) & (t[:-1] < kt[i + 1])
        expect = np.degrees(turn_angle[i, 0]) if long[i] else np.degrees(c[i, 0])
        assert steps[span].sum() == pytest.approx(expect, abs=1e-6 * max(expect, 1))


def test_long_turn_detours_are_the_segments_that_travel_half_a_turn_off():
    # Random keys, each segment wound two more revolutions about its chord (very different axes
    # a few frames apart): SQUAD's tangents swing some a revolution off. The oracle integrates
    # each segment's travel with scipy; SLERP travels every turn exactly and is never said.
    from addon.core.turns import DETOUR, long_turn_detours
    said = 0
    for seed in range(120):
        rng = np.random.default_rng(seed)
        keys = core.make_continuous(random_unit(rng, 4))
        kt = np.cumsum(rng.uniform(1, 10, 4))
        rots = Rotation.from_quat(keys[:, [1, 2, 3, 0]])
        chord = (rots[:-1].inv() * rots[1:]).as_rotvec()
        c = np.linalg.norm(chord, axis=1)
        turned = c + 4 * np.pi
        turns = chord / c[:, None] * turned[:, None]
        t = np.union1d(np.linspace(kt[0], kt[-1], 4001), kt)
        for method in ("SQUAD", "SLERP"):
            q = core.sample(keys, kt, t, method, turns=turns)
            r = Rotation.from_quat(q[:, [1, 2, 3, 0]])
            steps = (r[:-1].inv() * r[1:]).magnitude()
            travel = [steps[(t[:-1] >= kt[i]) & (t[:-1] < kt[i + 1])].sum() for i in range(3)]
            expect = [(i, travel[i], turned[i]) for i in range(3) if abs(travel[i] - turned[i]) > DETOUR]
            got = long_turn_detours(q, t, keys, kt, turns)
            assert [g[0] for g in got] == [e[0] for e in expect], (seed, method, got, expect)
            for g, e in zip(got, expect):
                assert g[1:] == pytest.approx(e[1:], rel=1e-9)
            if method == "SLERP":
                assert not got
            said += len(got)
    assert said > 0
    assert long_turn_detours(q, t, keys, kt, None) == []


@pytest.mark.parametrize("degrees, frames", [((400, 30), (1, 1.1, 5)), ((1600, 1600, 1600), (1, 2, 3, 4))])
def test_a_turn_the_check_times_cannot_follow_is_not_said(degrees, frames):
    # A spin about one axis, which SQUAD follows exactly, too fast for 8 checks a frame (or between
    # keys a tenth of a frame apart): its samples cannot show the turn, so no detour is claimed.
    from addon.core.turns import long_turn_detours
    angle = np.radians(np.r_[0, np.cumsum(degrees)])
    keys = core.make_continuous(np.stack([np.cos(angle / 2), 0 * angle, 0 * angle, np.sin(angle / 2)], axis=1))
    turns = np.zeros((len(degrees), 3))
    turns[:, 2] = np.radians(degrees)
    t = core.sample_grid(np.asarray(frames, float), 8)
    q = core.sample(keys, frames, t, "SQUAD", turns=turns)
    assert long_turn_detours(q, t, keys, np.asarray(frames, float), turns) == []

