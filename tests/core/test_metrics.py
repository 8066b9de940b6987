"""Figures of sampled flights against closed forms (the test's own numpy)."""

import numpy as np
import pytest

from addon.core import claims, sample_grid
from addon.core.metrics import flight_metrics, key_probe_times, key_velocity_jumps
from addon.core.verdicts import KEY_JUMP_DEG_PER_FRAME, verdict, with_verdicts


def about(axis, angle):
    """Unit quaternions of turns by ``angle`` (radians, array) about a unit ``axis``."""
    a = np.asarray(angle, dtype=np.float64)[..., None]
    return np.concatenate([np.cos(a / 2), np.sin(a / 2) * np.asarray(axis, dtype=np.float64)], axis=-1)


def accelerating(t, c=0.005):
    """A turn about z by c·t² radians: speed 2ct rad/frame, acceleration 2c."""
    return about([0, 0, 1], c * np.asarray(t) ** 2)


def two_rates(t, k=10.0, w1=0.02, w2=0.05, axis2=(1, 0, 0)):
    """Constant rate w1 about z until frame k, then w2 about ``axis2`` (a kink at k)."""
    t = np.asarray(t, dtype=np.float64)
    first = about([0, 0, 1], w1 * np.minimum(t, k))
    second = about(axis2, w2 * np.maximum(t - k, 0))
    aw, av = second[..., :1], second[..., 1:]               # second · first (world frame: applied after)
    bw, bv = first[..., :1], first[..., 1:]
    return np.concatenate([aw * bw - (av * bv).sum(-1, keepdims=True),
                           aw * bv + bw * av + np.cross(av, bv)], axis=-1)


def measured(curve, keys, per_frame=4, **kw):
    t = sample_grid(keys, per_frame)
    probes = key_probe_times(keys)
    return flight_metrics(curve(t), t, keys, key_probes=curve(probes), **kw)


def test_smooth_acceleration_has_no_jump_at_keys():
    keys = [0.0, 7.25, 20.0]
    m = measured(accelerating, keys)
    # a quarter-frame difference either side would report 2c · 1/4 rad/frame here
    assert m["max_key_velocity_jump_deg_per_frame"] < 1e-6
    assert m["rms_acceleration_deg_per_frame2"] == pytest.approx(np.degrees(0.01), rel=1e-6)
    assert m["peak_speed_deg_per_frame"] == pytest.approx(np.degrees(0.01 * (20 - 0.125)), rel=1e-6)
    assert m["peak_speed_frame"] == 19.75
    assert m["mean_speed_deg_per_frame"] == pytest.approx(np.degrees(0.005 * 20), rel=1e-6)
    assert m["travel_ratio"] == pytest.approx(1.0) and m["travelled_deg"] == pytest.approx(np.degrees(2.0))


@pytest.mark.parametrize("axis2", [(0, 0, 1), (1, 0, 0), (0, 0.6, 0.8)])
def test_kink_jump_is_the_change_of_angular_velocity(axis2):
    m = measured(lambda t: two_rates(t, axis2=axis2), [0.0, 10.0, 25.0])
    want = np.degrees(np.linalg.norm(0.05 * np.array(axis2) - 0.02 * np.array([0, 0, 1])))
    assert m["key_velocity_jumps_deg_per_frame"] == pytest.approx([want], rel=1e-6)
    assert m["key_velocity_jump_frames"] == [10.0]
    assert m["rms_acceleration_deg_per_frame2"] > 0
    jumps, before, after = key_velocity_jumps(two_rates([10.0], axis2=axis2), two_rates(key_probe_times([0, 10, 25]),
                                                                                         axis2=axis2))
    assert before[0] == pytest.approx(np.degrees([0, 0, 0.02]), abs=1e-9)
    assert after[0] == pytest.approx(np.degrees(0.05 * np.array(axis2)), abs=1e-9)


def test_detour_deviation_gimbal_and_channels():
    t = sample_grid([0.0, 10.0], 2)
    there = about([0, 0, 1], np.pi / 2 * t / 10)              # a quarter turn, the short way
    back = about([0, 0, 1], -1.5 * np.pi * t / 10)            # the same pose, reached the long way round
    euler = np.stack([np.zeros_like(t), np.radians(80 + t), np.zeros_like(t)], axis=1)
    m = flight_metrics(back, t, [0, 10], reference=there, euler=euler, raw_norms=np.linspace(1, 0.8, len(t)))
    assert m["geodesic_key_to_key_deg"] == pytest.approx(90.0)
    assert m["travelled_deg"] == pytest.approx(270.0)
    assert m["travel_ratio"] == pytest.approx(3.0)
    dev = np.abs((np.degrees(2 * np.pi * t / 10) + 180) % 360 - 180)       # 360°·t/10 apart, folded
    assert m["max_deviation_from_squad_deg"] == pytest.approx(180.0)
    assert m["mean_deviation_from_squad_deg"] == pytest.approx(dev.mean())
    assert m["gimbal_frames"] == [5.0, 6.0, 7.0, 8.0, 9.0, 10.0]      # Y within 5° of 90°
    assert m["max_euler_channel_step_deg"] == pytest.approx(0.5)
    assert m["min_quaternion_norm"] == pytest.approx(0.8)
    assert m["key_velocity_jumps_deg_per_frame"] == []


def test_keys_must_be_sampled_and_probed():
    t = np.arange(0, 10.5, 0.5)
    with pytest.raises(ValueError, match="key frame 2.2 is not among the sample times"):
        flight_metrics(accelerating(t), t, [0, 2.2, 10], key_probes=accelerating(key_probe_times([0, 2.2, 10])))
    with pytest.raises(ValueError, match="key_probes is needed"):
        flight_metrics(accelerating(t), t, [0, 2, 10])


def test_verdicts_are_derived_from_the_figures():
    smooth = measured(accelerating, [0.0, 7.25, 20.0])
    kinked = measured(lambda t: two_rates(t), [0.0, 10.0, 25.0])
    out = with_verdicts({"EULER": dict(smooth, gimbal_frame_count=3), "SLERP": dict(kinked, gimbal_frame_count=3)},
                        {"EULER": "Euler", "SLERP": "SLERP"})
    assert out["EULER"]["verdict"].startswith("Euler: 3 frames near gimbal lock, peak speed 11.4°/frame at frame 19.75")
    assert "no speed jumps at keys" in out["EULER"]["verdict"]
    assert "gimbal" not in out["SLERP"]["verdict"]                     # only an Euler twin has a gimbal
    assert f"speed jumps by up to {kinked['max_key_velocity_jump_deg_per_frame']:.2f}°/frame" in out["SLERP"]["verdict"]
    assert kinked["max_key_velocity_jump_deg_per_frame"] > KEY_JUMP_DEG_PER_FRAME
    assert "farther" in verdict("X", dict(smooth, travel_ratio=1.2)) and "farther" not in verdict("X", smooth)
    assert "|q| shrinks to 0.90" in verdict("X", dict(smooth, min_quaternion_norm=0.9))


def test_claims_in_plain_words_and_like_for_like_timings():
    c = claims.composition(n=20_000)
    assert c["pairs"] == 20_000 and c["quaternion_product_ns_per_pair"] > 0 and c["matrix_product_ns_per_pair"] > 0
    assert "16 multiplications with quaternions and 27 with rotation matrices" in c["plain"]
    lin = claims.linmat(about([0, 0, 1], [0.0, np.pi]))                # a half turn: the mean is singular in xy
    assert lin["min_singular_value"] == pytest.approx(0.0, abs=1e-12) and "shrunk to 0%" in lin["plain"]
    g = claims.gimbal_claim({"EULER": {"peak_speed_deg_per_frame": 9.0, "gimbal_frame_count": 4},
                             "SQUAD": {"peak_speed_deg_per_frame": 3.0}})
    assert g["peak_speed_ratio_euler_to_squad"] == 3.0 and "4 frames near gimbal lock" in g["plain"]
    assert claims.gimbal_claim({"SQUAD": {}}) is None


@pytest.mark.parametrize("jump_deg, said", [(0.1, True), (0.03, False)])
def test_verdicts_mention_jumps_above_the_documented_threshold(jump_deg, said):
    # docs/compare.md: "Verdicts mention jumps above 0.05°/frame" (the test's value, not the product's constant)
    w1 = 0.02
    m = measured(lambda t: two_rates(t, w1=w1, w2=w1 + np.radians(jump_deg), axis2=(0, 0, 1)), [0.0, 10.0, 25.0])
    assert m["max_key_velocity_jump_deg_per_frame"] == pytest.approx(jump_deg, rel=1e-6)
    v = verdict("SLERP", m)
    assert ("speed jumps by up to" in v) == said and ("no speed jumps at keys" in v) == (not said), v
