"""What a user gets from qflight.bake with its default settings (Tolerance 0.01°): few
Bezier keys, the key poses among them, within 0.01° of the exact SQUAD between frames.

The oracle is the test's own: the key poses and the baked flight are read from the
depsgraph with mathutils, and SQUAD is Shoemake's formula written here in mathutils
(the gimbal dive's key poses are evenly spaced, where the seed's SQUAD is Shoemake's)."""

import bpy
import numpy as np
import pytest
from mathutils import Quaternion

from addon import options
from addon.blender.animation import actions
from addon.samples.scenes import build_sample
from fidelity_oracle import world
from flight_scene import run

SUBFRAMES = 8            # checks per frame, as the bake's own measure


def angle_deg(a, b):
    """Angles between mathutils quaternions a[i] and b[i], in float64 (acos of a float32 w
    would resolve no finer than about 0.02°)."""
    a, b = np.array([tuple(q) for q in a], float), np.array([tuple(q) for q in b], float)
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    w = np.abs(np.einsum("ij,ij->i", a, b))
    v = np.linalg.norm(a[:, None, 0] * b[:, 1:] - b[:, None, 0] * a[:, 1:] - np.cross(a[:, 1:], b[:, 1:]), axis=1)
    return np.degrees(2 * np.arctan2(v, w))


def power(q, x):
    """q^x of a unit quaternion (the exponential map scaled)."""
    return Quaternion(q.to_exponential_map() * x)


def slerp(a, b, x):
    return a @ power(a.inverted() @ b, x)


def shoemake_squad(keys, key_frames, t):
    """Shoemake's SQUAD: s_i = q_i exp(-(log(q_i⁻¹q_{i+1}) + log(q_i⁻¹q_{i-1}))/4), s = q at
    the ends, squad = slerp(slerp(q_i, q_{i+1}, u), slerp(s_i, s_{i+1}, u), 2u(1-u))."""
    q = [keys[0].copy()]
    for k in keys[1:]:                                     # one sign: each key the short way
        q.append(k.copy() if q[-1].dot(k) >= 0 else -k)
    # log(p) is half p's rotation vector, so exp(-(log a + log b)/4) has rotation vector -(a + b)/4
    s = [q[0]] + [q[i] @ Quaternion(-((q[i].inverted() @ q[i + 1]).to_exponential_map()
                                      + (q[i].inverted() @ q[i - 1]).to_exponential_map()) / 4)
                  for i in range(1, len(q) - 1)] + [q[-1]]
    out = []
    for tt in t:
        i = min(max(int(np.searchsorted(key_frames, tt, side="right")) - 1, 0), len(q) - 2)
        u = (tt - key_frames[i]) / (key_frames[i + 1] - key_frames[i])
        out.append(slerp(slerp(q[i], q[i + 1], u), slerp(s[i], s[i + 1], u), 2 * u * (1 - u)))
    return out


def test_default_bake_is_few_keys_at_the_poses_within_the_tolerance(registered):
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    key_frames = np.array([k.frame for k in cam.qflight.keys])
    first, last = key_frames[0], key_frames[-1]
    poses = [m.to_quaternion() for m in world(cam, key_frames)]          # what Blender shows at the keys
    assert options.TOLERANCE.default == pytest.approx(0.01)
    assert cam.qflight.tolerance_deg == pytest.approx(0.01)            # the Flight tab's default

    assert run("bake", cam) == {"FINISHED"}                             # nothing but the defaults

    frames = int(last - first) + 1
    curves = [fc for fc in actions.object_fcurves(cam) if fc.data_path == "rotation_quaternion"]
    assert sorted(fc.array_index for fc in curves) == [0, 1, 2, 3]
    times = [sorted(kp.co[0] for kp in fc.keyframe_points) for fc in curves]
    assert all(ts == times[0] for ts in times)                          # keys shared by the four channels
    n_keys = len(times[0])
    assert n_keys <= frames // 4                                        # far fewer keys than frames
    assert set(key_frames) <= set(times[0])                             # the key poses are keys
    assert {kp.interpolation for fc in curves for kp in fc.keyframe_points} == {"BEZIER"}
    assert cam.qflight.last_keys == n_keys

    at_keys = [m.to_quaternion() for m in world(cam, key_frames)]
    assert angle_deg(at_keys, poses).max() < 1e-3  # the poses kept (float32 keys)

    t = np.arange(first, last + 1e-9, 1.0 / SUBFRAMES)
    held = [m.to_quaternion() for m in world(cam, t)]                   # Blender's own evaluation
    err = angle_deg(held, shoemake_squad(poses, key_frames, t)).max()
    print(f"\n  default bake: {n_keys} rotation keys for {frames} frames, max error {err:.5f}°")
    assert err <= 0.01
    assert cam.qflight.last_error_deg <= 0.01
