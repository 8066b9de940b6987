"""Constant-speed re-timing, location paths and error-bounded key reduction."""

import numpy as np
import pytest

from addon import core
from addon.core.metrics import speed_figures
from addon.core.paths import interpolate_locations
from addon.core.sparse import location_span_errors, reduce_keys, rotation_span_errors
from addon.core.timing import constant_speed_times, ease_profile
from addon.samples.flights import gimbal_dive
from flight_helpers import turn


@pytest.fixture
def dive():
    return gimbal_dive()


@pytest.mark.parametrize("method", list(core.METHODS))
def test_constant_speed_turns_evenly_over_the_same_duration(dive, method):
    frames = np.arange(dive.frames[0], dive.frames[-1] + 0.1, 0.5)
    ct = constant_speed_times(dive.quaternions, dive.frames, frames, method)
    assert ct[0] == dive.frames[0] and ct[-1] == pytest.approx(dive.frames[-1])
    assert np.all(np.diff(ct) >= 0)
    keyed = speed_figures(core.sample(dive.quaternions, dive.frames, frames, method), frames)
    even = speed_figures(core.sample(dive.quaternions, dive.frames, ct, method), frames)
    # SLERP's corners at the keys make the chord between two samples that straddle a
    # key a little shorter than the arc, so its measured speed dips there slightly.
    assert keyed["speed_cv"] > 0.1 and even["speed_cv"] < (1e-3 if method == "SQUAD" else 1e-2)
    assert even["mean"] == pytest.approx(keyed["mean"], rel=1e-3)        # same turn, same duration


def test_ease_in_and_out_start_and_stop_gently(dive):
    frames = np.arange(1, 97.01, 0.25)
    ct = constant_speed_times(dive.quaternions, dive.frames, frames, "SQUAD", 0.25, 0.25)
    q = core.sample(dive.quaternions, dive.frames, ct, "SQUAD")
    speed = np.degrees(np.linalg.norm(core.metrics.angular_velocity(q, frames), axis=1))
    assert speed[0] < 0.05 * speed.max() and speed[-1] < 0.05 * speed.max()
    cruise = speed[(frames[:-1] > 30) & (frames[:-1] < 65)]
    assert np.ptp(cruise) < 1e-2 * cruise.mean()


def test_ease_profile():
    tau = np.linspace(0, 1, 1001)
    s = ease_profile(tau, 0.3, 0.2)
    assert s[0] == 0 and s[-1] == pytest.approx(1) and np.all(np.diff(s) >= 0)
    v = np.diff(s) / np.diff(tau)
    assert np.abs(np.diff(v)).max() < 0.02                                  # C1: no speed jumps
    assert np.array_equal(ease_profile(tau), tau)
    with pytest.raises(ValueError, match=r"ease_in \(0.7\) and ease_out \(0.5\) must be in \[0, 1\] and add up"):
        ease_profile(tau, 0.7, 0.5)


def test_a_flight_that_does_not_turn_keeps_its_timing():
    q = np.tile([1.0, 0, 0, 0], (3, 1))
    frames = np.arange(0, 21.0)
    assert np.allclose(constant_speed_times(q, [0, 5, 20], frames), frames)


@pytest.mark.parametrize("mode", ["LINEAR", "SMOOTH"])
def test_paths_pass_the_key_positions(dive, mode):
    assert np.allclose(interpolate_locations(dive.locations, dive.frames, dive.frames, mode), dive.locations)
    outside = interpolate_locations(dive.locations, dive.frames, [-10, 1000], mode)
    assert np.allclose(outside, dive.locations[[0, -1]])


def test_smooth_path_is_c1_in_time_and_linear_is_not():
    pts = np.array([[0, 0, 0], [1, 3, 0], [5, 3, 1], [6, 0, 2], [6.5, -1, 2]], float)
    kt = np.array([0.0, 2.0, 12.0, 13.0, 30.0])
    e = 1e-5
    for tk in kt[1:-1]:
        p = interpolate_locations(pts, kt, [tk - 2 * e, tk - e, tk, tk + e, tk + 2 * e], "SMOOTH")
        left = (3 * p[2] - 4 * p[1] + p[0]) / (2 * e)
        right = (-3 * p[2] + 4 * p[3] - p[4]) / (2 * e)
        assert np.allclose(left, right, atol=1e-4)
        lin = interpolate_locations(pts, kt, [tk - e, tk, tk + e], "LINEAR")
        assert not np.allclose(lin[1] - lin[0], lin[2] - lin[1], atol=1e-7)


def test_smooth_path_does_not_overshoot_a_long_interval():
    # a big move in 1 frame next to a small one over 10 frames
    pts = np.array([[0, 0, 0], [10, 0, 0], [11, 0, 0]], float)
    kt = np.array([0.0, 1.0, 11.0])
    x = interpolate_locations(pts, kt, np.linspace(0, 11, 2001), "SMOOTH")[:, 0]
    assert np.all(np.diff(x) >= -1e-12) and x.max() <= 11 + 1e-12


def test_path_validation():
    with pytest.raises(ValueError, match="unknown location interpolation 'CUBIC'"):
        interpolate_locations(np.zeros((2, 3)), [0, 1], [0.5], "CUBIC")
    with pytest.raises(ValueError, match=r"locations must have shape \(K, 3\)"):
        interpolate_locations(np.zeros((2, 2)), [0, 1], [0.5])
    with pytest.raises(ValueError, match=r"locations\[1\] is not finite"):
        interpolate_locations([[0, 0, 0], [np.nan, 0, 0]], [0, 1], [0.5])


def blender_style_error(t, q, keep):
    """Independent check: per-channel linear interpolation of float32 keys, normalized."""
    k32 = q[keep].astype(np.float32).astype(float)
    lin = np.stack([np.interp(t, t[keep], k32[:, c]) for c in range(4)], axis=1)
    return np.degrees(core.angle_between(lin, q)).max()


@pytest.mark.parametrize("tol", [0.001, 0.01, 0.1, 1.0])
def test_sparse_rotation_keys_stay_within_tolerance(dive, tol):
    t = np.arange(1, 97.001, 0.25)
    q = core.sample(dive.quaternions, dive.frames, t, "SQUAD")
    keep = reduce_keys(len(t), rotation_span_errors(t, q), tol)
    assert keep[0] == 0 and keep[-1] == len(t) - 1 and np.all(np.diff(keep) > 0)
    assert blender_style_error(t, q, keep) <= tol
    if tol >= 0.01:
        assert len(keep) < len(t) / 2


def test_sparse_keys_shrink_with_looser_tolerance(dive):
    t = np.arange(1, 97.001, 0.25)
    q = core.sample(dive.quaternions, dive.frames, t, "SQUAD")
    counts = [len(reduce_keys(len(t), rotation_span_errors(t, q), tol)) for tol in (0.001, 0.01, 0.1, 1.0)]
    assert counts == sorted(counts, reverse=True) and counts[-1] < counts[0] / 4


def test_zero_tolerance_keeps_every_sample_and_must_keep_is_kept(dive):
    t = np.arange(1, 97.001, 1.0)
    q = core.sample(dive.quaternions, dive.frames, t, "SLERP")
    assert np.array_equal(reduce_keys(len(t), rotation_span_errors(t, q), 0.0), np.arange(len(t)))
    keep = reduce_keys(len(t), rotation_span_errors(t, q), 5.0, must_keep=[24, 48])
    assert {24, 48} <= set(keep.tolist())
    with pytest.raises(ValueError, match="tolerance must be >= 0"):
        reduce_keys(10, rotation_span_errors(t, q), -1)


def test_sparse_locations(dive):
    t = np.arange(1, 97.001, 0.5)
    p = interpolate_locations(dive.locations, dive.frames, t, "SMOOTH")
    keep = reduce_keys(len(t), location_span_errors(t, p), 1e-2)
    lin = np.stack([np.interp(t, t[keep], p[keep, c].astype(np.float32)) for c in range(3)], axis=1)
    assert np.linalg.norm(lin - p, axis=1).max() <= 1e-2 and len(keep) < len(t) / 2
    # straight segments need only their ends
    p_lin = interpolate_locations(dive.locations, dive.frames, t, "LINEAR")
    keep = reduce_keys(len(t), location_span_errors(t, p_lin), 1e-4)
    assert len(keep) == len(dive.frames)


def test_sparse_on_a_turn_chain():
    q_keys = turn([([0, 0, 1], 90), ([1, 0, 0], 90)])
    t = np.arange(0, 40.001, 0.5)
    q = core.sample(q_keys, [0, 20, 40], t, "SLERP")
    keep = reduce_keys(len(t), rotation_span_errors(t, q), 0.05)
    assert blender_style_error(t, q, keep) <= 0.05


def test_a_long_hold_needs_few_keys_and_bounded_memory():
    t = np.arange(0, 20_001.0)
    q = np.tile([1.0, 0, 0, 0], (len(t), 1))
    keep = reduce_keys(len(t), rotation_span_errors(t, q), 0.01)
    assert len(keep) <= len(t) // 512 + 2
