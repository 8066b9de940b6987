"""glTF curves (addon/core/gltf_curves.py). Oracles: the test's own cubic Bezier (de Casteljau) and
Hermite written out here, scipy's Slerp, and the core's bit-exact Blender F-curve evaluator."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from addon import core
from addon.core import fcurve_eval, gltf_curves as gc
from addon.core.hermite import bezier_keys


def _rng(seed=7):
    return np.random.default_rng(seed)


def _path(rng, n=9):
    """A continuous quaternion curve's keys with slopes (per frame), on uneven frames."""
    frames = np.cumsum(rng.uniform(3, 12, n))
    q = core.make_continuous(core.normalize(rng.normal(size=(n, 4)) * [1, .4, .4, .4] + [1, 0, 0, 0]))
    slope = rng.normal(scale=0.03, size=(n, 4))
    return frames, q, slope


def _de_casteljau(p0, p1, p2, p3, s):
    s = s[:, None]
    a, b, c = p0 + s * (p1 - p0), p1 + s * (p2 - p1), p2 + s * (p3 - p2)
    d, e = a + s * (b - a), b + s * (c - b)
    return d + s * (e - d)


def _blender(keys, frames):
    """Blender's own playback of Bezier keys: the bit-exact evaluator, each channel, normalized."""
    cols = [fcurve_eval.evaluate(fcurve_eval.CurveKeys(keys.x, keys.y[:, i], keys.lx, keys.ly[:, i], keys.rx,
                                                       keys.ry[:, i], ["BEZIER"] * len(keys.x)), frames)
            for i in range(4)]
    return core.normalize(np.column_stack(cols))


def test_cubicspline_is_the_specifications_hermite_then_normalized():
    rng = _rng()
    times = np.cumsum(rng.uniform(0.1, 0.6, 6))
    v, a, b = (rng.normal(size=(6, 4)) for _ in range(3))
    out = np.stack([a, v, b], axis=1)
    t = np.sort(rng.uniform(times[0], times[-1], 300))
    got = gc.evaluate_sampler(times, out.reshape(-1), "CUBICSPLINE", t)
    k = np.searchsorted(times, t, side="right") - 1
    td = times[k + 1] - times[k]
    s = (t - times[k]) / td
    # the Hermite written as a Bezier with control points a third of the tangents along
    ref = np.array([_de_casteljau(v[i][None], (v[i] + b[i] * d / 3)[None], (v[i + 1] - a[i + 1] * d / 3)[None],
                                  v[i + 1][None], np.array([si]))[0] for i, d, si in zip(k, td, s)])
    ref = ref / np.linalg.norm(ref, axis=1, keepdims=True)
    assert np.abs(got - ref).max() < 1e-12
    assert np.allclose(gc.evaluate_sampler(times, out, "CUBICSPLINE", [times[0] - 1, times[-1] + 1]),
                       core.normalize(v[[0, -1]]))


def test_linear_rotation_is_slerp_the_short_way_as_scipy():
    rng = _rng(3)
    times = np.cumsum(rng.uniform(0.1, 0.5, 8))
    q = core.normalize(rng.normal(size=(8, 4)))            # (x, y, z, w), signs at random
    t = np.sort(rng.uniform(times[0], times[-1], 400))
    got = gc.evaluate_sampler(times, q, "LINEAR", t)
    ref = Slerp(times, Rotation.from_quat(q))(t).as_quat()
    assert gc.angle_deg(got, ref).max() < 1e-9
    assert np.allclose(np.linalg.norm(got, axis=1), 1.0)


def test_step_holds_each_key_until_the_next():
    times = np.array([0.0, 1.0, 2.0])
    v = np.array([[0.0], [1.0], [5.0]])
    got = gc.evaluate_sampler(times, v, "STEP", [-1, 0, 0.5, 0.999, 1.0, 1.5, 2.0, 3.0], rotation=False)
    assert got.ravel().tolist() == [0, 0, 0, 0, 1, 1, 5, 5]
    with pytest.raises(ValueError):
        gc.evaluate_sampler(times, v, "CUBIC", [0.5])


def test_bezier_keys_at_thirds_are_a_cubicspline_blender_plays_exactly():
    rng = _rng(11)
    frames, q, slope = _path(rng)
    keys = bezier_keys(frames, q, slope, slope)
    assert gc.handles_at_thirds(keys.x, keys.lx, keys.rx)
    fps = 24.0
    times, v, a, b = gc.bezier_to_cubicspline(keys.x, keys.y, keys.lx, keys.ly, keys.rx, keys.ry, fps)
    t = np.linspace(frames[0], frames[-1], 2000)
    ours = gc.evaluate_sampler(times, np.stack([a, v, b], 1), "CUBICSPLINE", t / fps, rotation=False)
    ours = ours / np.linalg.norm(ours, axis=1, keepdims=True)
    assert gc.angle_deg(ours, _blender(keys, t)).max() < 2e-4       # float32 storage and Blender's solve
    assert np.allclose(times, keys.x / fps)


def test_handles_not_at_thirds_refit_within_the_tolerance_and_say_the_cost():
    rng = _rng(5)
    frames, q, slope = _path(rng, 7)
    slope = slope * 8
    keys = bezier_keys(frames, q, slope, slope, 0.55, 0.55)        # the sparse fit's λ ≠ 1
    assert not gc.handles_at_thirds(keys.x, keys.lx, keys.rx)
    t = np.linspace(frames[0], frames[-1], 3000)
    blender = _blender(keys, t)
    times, v, a, b = gc.bezier_to_cubicspline(keys.x, keys.y, keys.lx, keys.ly, keys.rx, keys.ry, 1.0)
    direct = gc.evaluate_sampler(times, np.stack([a, v, b], 1), "CUBICSPLINE", t, rotation=False)
    assert gc.angle_deg(direct, blender).max() > 0.01                # written as it is it plays differently
    kf, kv, ka, kb, worst = gc.refit_at_thirds(keys.x, keys.y, keys.lx, keys.ly, keys.rx, keys.ry, 0.001)
    refit = gc.evaluate_sampler(kf, np.stack([ka, kv, kb], 1), "CUBICSPLINE", t, rotation=False)
    assert worst <= 0.001 and gc.angle_deg(refit, blender).max() < 0.0015
    assert len(kf) >= len(keys.x) and set(keys.x.tolist()) <= set(kf.tolist())


def test_refit_of_keys_at_thirds_costs_nothing():
    frames, q, slope = _path(_rng(9))
    keys = bezier_keys(frames, q, slope, slope)
    kf, kv, ka, kb, worst = gc.refit_at_thirds(keys.x, keys.y, keys.lx, keys.ly, keys.rx, keys.ry, 0.001)
    assert len(kf) == len(keys.x) and worst < 1e-4


def test_a_key_negated_with_its_tangents_plays_the_same_and_without_them_far_off():
    frames, q, slope = _path(_rng(2))
    keys = bezier_keys(frames, q, slope, slope)
    times, v, a, b = gc.bezier_to_cubicspline(keys.x, keys.y, keys.lx, keys.ly, keys.rx, keys.ry, 24.0)
    t = np.linspace(times[0], times[-1], 1500)
    play = lambda v_, a_, b_: gc.evaluate_sampler(times, np.stack([a_, v_, b_], 1), "CUBICSPLINE", t)
    good = play(v, a, b)
    flip = np.ones((len(v), 1))
    flip[3] = flip[6] = -1
    assert len(gc.opposite_neighbours(v * flip)) == 4
    v2, a2, b2 = gc.make_continuous_keys(v * flip, a * flip, b * flip)
    assert len(gc.opposite_neighbours(v2)) == 0
    assert gc.angle_deg(play(v2, a2, b2), good).max() < 1e-9
    # glTF-Blender-IO #1072: the key's sign flipped, its tangents not
    assert gc.angle_deg(play(v * flip, a, b), good).max() > 90


def test_gltf_order_round_trip():
    q = _rng().normal(size=(5, 4))
    assert np.array_equal(gc.from_gltf_order(gc.to_gltf_order(q)), q)
    assert gc.to_gltf_order([1, 2, 3, 4]).tolist() == [2, 3, 4, 1]
