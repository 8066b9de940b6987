"""Bake with Smooth: a jittery recorded camera becomes a few smooth keys within the bound.

Oracle: the depsgraph's world matrices (before the bake: the recording; after it: the
flight), the test's own numpy (SLERP and SQUAD between the recorded frames, angles, RMS
angular acceleration); the truth is the recording's known smooth path.
"""

import re

import bpy
import numpy as np
import pytest

from addon.blender.animation import actions
from addon.blender.compare.native import euler_keys
from addon.blender.animation.keyframes import key_property
from addon.samples.flights import recording
from flight_scene import curve_snapshot, run

DEG = 1.0
PER_FRAME = 8


def _q(m):
    return np.array([tuple(x.to_quaternion()) for x in m])


def _world(obj, times):
    """World orientations (n, 4) and locations (n, 3) the depsgraph gives at ``times``."""
    sc = bpy.context.scene
    q, p = [], []
    for t in times:
        f = int(np.floor(t))
        sc.frame_set(f, subframe=float(t - f))
        q.append(tuple(obj.matrix_world.to_quaternion()))
        p.append(tuple(obj.matrix_world.translation))
    return np.array(q), np.array(p)


def _angle_deg(a, b):
    d = np.abs(np.sum(a * b, axis=-1)) / (np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1))
    return np.degrees(2 * np.arccos(np.clip(d, -1, 1)))


def _continuous(q):
    return q * np.sign(np.concatenate([[1.0], np.cumprod(np.sign(np.sum(q[1:] * q[:-1], axis=1)))]))[:, None]


def _slerp(a, b, u):
    """The test's own SLERP from ``a`` to ``b`` (m, 4) at ``u`` (m, 1)."""
    om = np.arccos(np.clip(np.sum(a * b, axis=1), -1, 1))[:, None]
    s = np.sin(om)
    small = s < 1e-9
    wa = np.where(small, 1 - u, np.sin((1 - u) * om) / np.where(small, 1, s))
    wb = np.where(small, u, np.sin(u * om) / np.where(small, 1, s))
    return wa * a + wb * b


def _segments(frames, t):
    i = np.clip(np.searchsorted(frames, t, side="right") - 1, 0, len(frames) - 2)
    return i, ((t - frames[i]) / (frames[i + 1] - frames[i]))[:, None]


def _slerp_between_frames(frames, q, t):
    """The test's own SLERP of ``q`` (n, 4) at ``frames`` to times ``t``."""
    q = _continuous(q)
    i, u = _segments(frames, t)
    return _slerp(q[i], q[i + 1], u)


def _mul(a, b):
    return np.column_stack([a[:, 0] * b[:, 0] - np.sum(a[:, 1:] * b[:, 1:], axis=1),
                            a[:, :1] * b[:, 1:] + b[:, :1] * a[:, 1:] + np.cross(a[:, 1:], b[:, 1:])])


def _log(q):
    n = np.linalg.norm(q[:, 1:], axis=1)
    return q[:, 1:] * (np.arctan2(n, q[:, 0]) / np.where(n > 0, n, 1))[:, None]


def _exp(v):
    n = np.linalg.norm(v, axis=1)
    return np.column_stack([np.cos(n), v * (np.sin(n) / np.where(n > 0, n, 1))[:, None]])


def _squad_between_frames(frames, q, t):
    """The test's own SQUAD (Shoemake's, evenly spaced keys) of ``q`` (n, 4) at ``frames`` to times ``t``:
    ``s_i = q_i exp(-(log(q_i⁻¹ q_i+1) + log(q_i⁻¹ q_i-1)) / 4)``, ``s = q`` at the ends."""
    q = _continuous(q)
    inv = q * np.array([1.0, -1, -1, -1])
    s = q.copy()
    s[1:-1] = _mul(q[1:-1], _exp(-(_log(_mul(inv[1:-1], q[2:])) + _log(_mul(inv[1:-1], q[:-2]))) / 4))
    i, u = _segments(frames, t)
    return _slerp(_slerp(q[i], q[i + 1], u), _slerp(s[i], s[i + 1], u), 2 * u * (1 - u))


def _rms_acc(q, t):
    q = _continuous(q / np.linalg.norm(q, axis=1)[:, None])
    a, b = q[:-1], q[1:]
    # relative rotation b a⁻¹ (world axes), as a rotation vector
    w0, v0, w1, v1 = a[:, 0], -a[:, 1:], b[:, 0], b[:, 1:]
    rw = w1 * w0 - np.sum(v1 * v0, axis=1)
    rv = w1[:, None] * v0 + w0[:, None] * v1 + np.cross(v1, v0)
    rv = rv * np.sign(rw)[:, None]
    n = np.linalg.norm(rv, axis=1)
    ang = 2 * np.arctan2(n, np.abs(rw))
    w = np.degrees(rv * (ang / np.where(n > 0, n, 1))[:, None]) / np.diff(t)[:, None]
    mid = 0.5 * (t[1:] + t[:-1])
    return float(np.sqrt(((np.diff(w, axis=0) / np.diff(mid)[:, None]) ** 2).sum(axis=1).mean()))


def recorded_camera(kind, seed, parent=False):
    """A camera keyed on every frame with the recording (Euler XYZ and location, as auto-keying
    records them), its key poses captured."""
    rec = recording(kind, 240, seed, jitter_location=0.02)
    cam = bpy.data.objects.new("Rec", bpy.data.cameras.new("Rec"))
    bpy.context.scene.collection.objects.link(cam)
    if parent:
        rig = bpy.data.objects.new("Rig", None)
        bpy.context.scene.collection.objects.link(rig)
        rig.rotation_euler, rig.location = (0.3, -0.5, 1.2), (2.0, 1.0, 0.5)
        cam.parent = rig
    cam.rotation_mode = "XYZ"
    key_property(cam, "rotation_euler", rec.frames, euler_keys(rec.quaternions, "XYZ"))
    key_property(cam, "location", rec.frames, rec.locations)
    run("capture_keys", cam)
    return rec, cam


@pytest.mark.parametrize("kind,seed,parent,deg", [("slow_pan", 0, False, 1.0), ("handheld", 1, False, 0.5),
                                                  ("gimbal", 2, False, 1.0), ("shot", 3, True, 0.6)])
def test_a_recorded_camera_becomes_a_few_smooth_keys_within_the_bound(registered, kind, seed, parent, deg):
    rec, cam = recorded_camera(kind, seed, parent)
    f = rec.frames
    tc = np.arange(f[0] * PER_FRAME, f[-1] * PER_FRAME + 1) / PER_FRAME
    recorded_q, recorded_p = _world(cam, f)
    parent_q = _q([cam.parent.matrix_world]) if parent else np.array([[1.0, 0, 0, 0]])
    assert run("bake", cam, smooth_deg=deg, method="SLERP", location_tolerance=0.1) == {"FINISHED"}
    flight_q, flight_p = _world(cam, tc)
    departure = _angle_deg(flight_q, _slerp_between_frames(f, recorded_q, tc))
    assert departure.max() <= deg, f"{departure.max():.3f}° from the recording"
    assert cam.qflight.last_error_deg == pytest.approx(departure.max(), abs=2e-3)   # the figure shown
    at = np.searchsorted(tc, f)
    # the truth in world space: the parent's turn times the recording's truth
    pw, pv = parent_q[0, 0], parent_q[0, 1:]
    tw, tv = rec.truth_quaternions[:, 0], rec.truth_quaternions[:, 1:]
    truth = np.column_stack([pw * tw - tv @ pv, pw * tv + tw[:, None] * pv + np.cross(pv, tv)])
    to_truth = np.sqrt(np.mean(_angle_deg(flight_q[at], truth) ** 2))
    recorded = np.sqrt(np.mean(_angle_deg(recorded_q, truth) ** 2))
    assert to_truth < 0.7 * recorded, f"{to_truth:.3f}° from the truth; the recording {recorded:.3f}°"
    jitter_before, jitter_after = _rms_acc(recorded_q, f), _rms_acc(flight_q[at], f)
    assert jitter_after < 0.5 * jitter_before
    assert cam.qflight.last_jitter_before == pytest.approx(jitter_before, rel=1e-3)
    assert cam.qflight.last_jitter_after == pytest.approx(jitter_after, rel=2e-2)
    rot = [fc for fc in actions.object_fcurves(cam) if fc.data_path == "rotation_quaternion"]
    assert len(rot) == 4 and all(len(fc.keyframe_points) <= 0.1 * len(f) for fc in rot)
    assert cam.qflight.last_keys == len(rot[0].keyframe_points)
    # location: within its bound of the recording (in the parent's space: the rig does not scale)
    p_rec = np.stack([np.interp(tc, f, recorded_p[:, i]) for i in range(3)], axis=1)
    assert np.linalg.norm(flight_p - p_rec, axis=1).max() <= 0.1
    loc = [fc for fc in actions.object_fcurves(cam) if fc.data_path == "location"]
    assert all(len(fc.keyframe_points) <= 0.1 * len(f) for fc in loc)


def test_the_report_says_what_went(registered, capfd):
    rec, cam = recorded_camera("shot", 5)
    assert run("bake", cam, smooth_deg=DEG, timing="CONSTANT_SPEED", tolerance_deg=0.5) == {"FINISHED"}
    out = capfd.readouterr().out
    assert "Constant Speed timing (and its ease) does not apply with Smooth" in out
    assert f"Tolerance 0.5° does not apply with Smooth: the smoothed keys keep within Smooth ({DEG:g}°)" in out
    assert "the flight passes within 1° of each of the 240 recorded key poses, not through them" in out
    line = next(s for s in out.splitlines() if "Baked a smoothed recording" in s)
    assert f"jitter (RMS angular acceleration) {cam.qflight.last_jitter_before:.4f} → " \
           f"{cam.qflight.last_jitter_after:.4f}°/frame²" in line
    assert f"largest departure from the recording {cam.qflight.last_error_deg:.3f}°" in line
    assert f"{cam.qflight.last_keys} rotation keys for 240 recorded poses" in line


def _state(obj):
    ad = obj.animation_data
    return (ad.action.name if ad and ad.action else None, obj.rotation_mode, obj.qflight.is_baked,
            curve_snapshot(actions.object_fcurves(obj)), sorted(a.name for a in bpy.data.actions))


@pytest.mark.parametrize("value,shown", [(-0.5, "-0.5"), (float("nan"), "nan"), (1e9, "1e+09"), (11.0, "11")])
def test_bad_smooth_values_are_refused_in_one_line(registered, value, shown):
    rec, cam = recorded_camera("slow_pan", 0)
    before = _state(cam)
    with pytest.raises(RuntimeError) as err:
        run("bake", cam, smooth_deg=value)
    line = str(err.value).strip().removeprefix("Error: ")
    assert line == f"Smooth {shown} is out of range; accepted: numbers from 0 to 10 degrees (0 = off)"
    assert len(line) <= 200 and "\n" not in line
    assert _state(cam) == before


def test_two_key_poses_are_no_recording(registered):
    rec, cam = recorded_camera("slow_pan", 0)
    while len(cam.qflight.keys) > 2:
        cam.qflight.keys.remove(2)
    before = _state(cam)
    with pytest.raises(RuntimeError, match="Smooth needs a recording .* 'Rec' has 2 key pose"):
        run("bake", cam, smooth_deg=DEG)
    assert _state(cam) == before


def test_smooth_zero_passes_through_every_pose(registered):
    rec, cam = recorded_camera("handheld", 0)
    assert run("bake", cam, smooth_deg=0.0) == {"FINISHED"}
    q, _ = _world(cam, rec.frames)
    assert _angle_deg(q, rec.quaternions).max() < 0.02


def test_a_bound_finer_than_slerp_corners_is_said(registered, capfd):
    """SLERP between recorded poses turns a corner at each; a smooth curve cannot follow them
    within a tiny bound: the bake says so with the departure the test measures itself (the
    depsgraph's flight against the test's own SLERP of the recording). SQUAD reads the recording
    smoothly: that bake keeps the bound (against the test's own SQUAD) and says nothing."""
    rec, cam = recorded_camera("handheld", 2)
    f = rec.frames
    tc = np.arange(f[0] * PER_FRAME, f[-1] * PER_FRAME + 1) / PER_FRAME
    recorded_q, _ = _world(cam, f)
    assert run("bake", cam, smooth_deg=0.02, method="SLERP") == {"FINISHED"}
    out = capfd.readouterr().out
    departure = _angle_deg(_world(cam, tc)[0], _slerp_between_frames(f, recorded_q, tc))
    assert departure.max() > 0.02                                       # the bound is not kept: said
    m = re.search(r"Smooth 0\.02° is finer than a smooth curve can follow this recording \(SLERP turns a corner at "
                  r"every recorded pose[^)]*\): the largest departure is (\d+\.\d{3})° at frame ([\d.]+)", out)
    assert m, out
    said, frame = float(m[1]), float(m[2])
    assert said == pytest.approx(departure.max(), abs=2e-3)
    assert departure[np.searchsorted(tc, frame)] == pytest.approx(departure.max(), abs=2e-3)   # where it is
    assert run("bake", cam, smooth_deg=0.02, method="SQUAD") == {"FINISHED"}
    assert "is finer than a smooth curve" not in capfd.readouterr().out
    assert _angle_deg(_world(cam, tc)[0], _squad_between_frames(f, recorded_q, tc)).max() <= 0.02


def test_restore_puts_the_recording_back(registered):
    rec, cam = recorded_camera("gimbal", 4)
    before = curve_snapshot(actions.object_fcurves(cam))
    assert run("bake", cam, smooth_deg=DEG) == {"FINISHED"}
    assert cam.rotation_mode == "QUATERNION" and cam.qflight.is_baked
    assert run("restore_keys", cam) == {"FINISHED"}
    assert cam.rotation_mode == "XYZ" and curve_snapshot(actions.object_fcurves(cam)) == before
    q, _ = _world(cam, rec.frames)
    assert _angle_deg(q, rec.quaternions).max() < 1e-3
