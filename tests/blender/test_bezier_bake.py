"""Bezier rotation bake: exact between frames, sparse within tolerance, measured on what Blender plays.

Oracles: the core's curve evaluated independently of the bake (``core.sample`` on the
check grid), Blender's own ``fcurve.evaluate`` and the depsgraph's ``matrix_world``
at 8 subframes per frame.
"""

from types import SimpleNamespace

import bpy
import numpy as np
import pytest

from addon import core
from addon.blender.animation import actions
from addon.blender.animation import keyframes
from addon.blender.animation import curves as anim_curves
from addon.core.timing import constant_speed_times
from flight_scene import evaluated_rotations, keyed_camera, run
from addon.samples.flights import gimbal_dive

PER_FRAME = 8


@pytest.fixture
def cam(registered):
    cam = keyed_camera()
    assert run("capture_keys", cam) == {"FINISHED"}
    return cam


def poses(obj):
    """The captured key poses as the bake reads them (float32)."""
    k = obj.qflight.keys
    frames = np.array([p.frame for p in k])
    order = np.argsort(frames)
    return frames[order], np.array([tuple(p.rotation) for p in k])[order]


def curves(obj):
    return {fc.array_index: fc for fc in actions.object_fcurves(obj) if fc.data_path == "rotation_quaternion"}


def held(obj, t):
    fcs = curves(obj)
    return np.array([list(map(fcs[i].evaluate, t.tolist())) for i in range(4)]).T


def errors_deg(obj, method="SQUAD", clamp=False, times=None):
    """Largest angle from the exact curve at 8 per frame: F-curves, depsgraph, and the grid."""
    frames, quats = poses(obj)
    t = core.sample_grid(frames, PER_FRAME) if times is None else times
    exact = core.sample(quats, frames, t, method, clamp)
    f_err = np.degrees(core.angle_between(held(obj, t), exact)).max()
    d_err = np.degrees(core.angle_between(evaluated_rotations(obj, t), exact)).max()
    return f_err, d_err


def slopes_at_keys(fc, e=0.02):
    """One-sided slopes of the evaluated curve at each inner key (second-order differences)."""
    out = []
    for kp in list(fc.keyframe_points)[1:-1]:
        x, f = kp.co[0], fc.evaluate
        out.append(((3 * f(x) - 4 * f(x - e) + f(x - 2 * e)) / (2 * e),
                    (-3 * f(x) + 4 * f(x + e) - f(x + 2 * e)) / (2 * e)))
    return np.array(out)


@pytest.mark.parametrize("method", list(core.METHODS))
def test_dense_bake_is_exact_between_frames(cam, method):
    assert run("bake", cam, method=method, tolerance_deg=0.0) == {"FINISHED"}
    f_err, d_err = errors_deg(cam, method)
    assert f_err < 0.01 and d_err < 0.01
    frames, _ = poses(cam)
    for fc in curves(cam).values():
        kp = fc.keyframe_points
        assert len(kp) == 97 and {k.interpolation for k in kp} == {"BEZIER"}
        free = {k.co[0] for k in kp if k.handle_left_type == "FREE"}
        aligned = {k.co[0] for k in kp if k.handle_left_type == "ALIGNED"}
        assert {k.handle_right_type for k in kp if k.co[0] in free} <= {"FREE"}
        # FREE exactly where the velocity jumps (SLERP at its inner key poses), else ALIGNED
        assert free == (set(frames[1:-1]) if method == "SLERP" else set())
        assert len(free) + len(aligned) == 97
    # the reported figure is the one measured between frames, not the float32 rounding at them
    assert cam.qflight.last_error_deg == pytest.approx(f_err, rel=0.05, abs=2e-6)


def test_dense_linear_keys_would_miss_between_frames(cam):
    # Sanity of the measure: the same keys as LINEAR (what the bake wrote before) are off
    # by more than the 0.01° target between frames on this fast flight.
    run("bake", cam, tolerance_deg=0.0)
    fcs = curves(cam)
    for fc in fcs.values():
        for kp in fc.keyframe_points:
            kp.interpolation = "LINEAR"
        fc.update()
    assert errors_deg(cam)[0] > 0.02


@pytest.mark.parametrize("tol", [0.01, 0.05])
def test_sparse_bake_within_tolerance_at_every_subframe(cam, tol):
    assert run("bake", cam, tolerance_deg=tol) == {"FINISHED"}
    f_err, d_err = errors_deg(cam)
    assert f_err <= tol and d_err <= tol + 1e-5
    assert cam.qflight.last_error_deg == pytest.approx(f_err, abs=1e-5)     # measured, same grid
    frames, quats = poses(cam)
    fc0 = curves(cam)[0]
    key_frames = np.array([kp.co[0] for kp in fc0.keyframe_points])
    assert np.isin(frames, key_frames).all()                               # the poses are keys
    at_poses = held(cam, frames)
    assert np.degrees(core.angle_between(at_poses, quats)).max() < 1e-4
    assert len(key_frames) < 97 / 5
    for fc in curves(cam).values():                                         # keys shared by all channels
        assert [kp.co[0] for kp in fc.keyframe_points] == key_frames.tolist()
        assert {kp.handle_left_type for kp in fc.keyframe_points} == {"ALIGNED"}
        s = slopes_at_keys(fc)
        assert np.abs(s[:, 0] - s[:, 1]).max() < 2e-4                      # C1 at every key


def test_sparse_slerp_keeps_its_corners_free(cam):
    run("bake", cam, method="SLERP", tolerance_deg=0.05)
    f_err, d_err = errors_deg(cam, "SLERP")
    assert f_err <= 0.05 and d_err <= 0.05 + 1e-5
    frames, _ = poses(cam)
    for fc in curves(cam).values():
        types = {kp.co[0]: kp.handle_left_type for kp in fc.keyframe_points}
        assert all(types[f] == "FREE" for f in frames[1:-1])
        jumps = np.abs(np.diff(slopes_at_keys(fc), axis=1)).max()
        assert jumps > 1e-3                                                # the corners are kept


def test_a_key_inserted_by_hand_keeps_the_curve_smooth(cam):
    run("bake", cam, tolerance_deg=0.05)
    before = errors_deg(cam)[0]
    fcs = curves(cam)
    frames = [kp.co[0] for kp in fcs[0].keyframe_points]
    between = next(f + 3.0 for f, g in zip(frames, frames[1:]) if g - f > 6)
    bpy.context.scene.frame_set(int(between))
    cam.keyframe_insert("rotation_quaternion", frame=between)               # as an animator does
    assert len(fcs[0].keyframe_points) == len(frames) + 1
    for fc in fcs.values():
        s = slopes_at_keys(fc)
        assert np.abs(s[:, 0] - s[:, 1]).max() < 2e-4
    assert errors_deg(cam)[0] <= max(before, 0.05) + 1e-4


def test_clamp_overshoot_follows_the_clamped_curve(registered):
    # Pan right 60° then back 50°: Shoemake's SQUAD swings past the turning pose.
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "QUATERNION"
    frames = np.array([1.0, 11.0, 21.0])
    quats = core.from_axis_angle([0, 0, 1], np.radians([0, 60, 10]))
    keyframes.key_property(cam, "rotation_quaternion", frames, quats)
    run("capture_keys", cam)
    for clamp in (False, True):
        assert run("bake", cam, clamp=clamp, tolerance_deg=0.01) == {"FINISHED"}
        f_err, d_err = errors_deg(cam, clamp=clamp)
        assert f_err <= 0.01 and d_err <= 0.01 + 1e-5
        t = core.sample_grid(frames, PER_FRAME)
        swing = np.degrees(core.angle_between(quats[0], evaluated_rotations(cam, t))).max()
        assert (swing <= 60 + 0.01) if clamp else (swing > 60.03)


@pytest.mark.parametrize("method", list(core.METHODS))
def test_constant_speed_dense_bake_is_exact_between_frames(cam, method):
    run("bake", cam, method=method, timing="CONSTANT_SPEED", ease_in=0.2, ease_out=0.2)
    frames, quats = poses(cam)
    t = core.sample_grid(frames, PER_FRAME)
    exact = core.sample(quats, frames, constant_speed_times(quats, frames, t, method, 0.2, 0.2), method)
    assert np.degrees(core.angle_between(held(cam, t), exact)).max() < 0.01
    free = [kp.co[0] for kp in curves(cam)[0].keyframe_points if kp.handle_left_type == "FREE"]
    # SLERP's corners, passed at other frames than the poses' own, are keys with free handles
    assert len(free) == (len(frames) - 2 if method == "SLERP" else 0)
    assert all(f != int(f) for f in free)


def test_fractional_key_frames_and_subframes(registered):
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "QUATERNION"
    # 12.004 lies 0.004 frames from a sample: Blender would merge two keys that close
    frames = np.array([1.0, 7.5, 12.004, 20.25, 31.0])
    quats = core.from_euler(np.radians([(80, 0, 0), (70, 20, 40), (72, 10, 70), (60, 0, 110), (75, -10, 150)]),
                            "XYZ")
    keyframes.key_property(cam, "rotation_quaternion", frames, quats)
    run("capture_keys", cam)
    for tol in (0.0, 0.01):
        run("bake", cam, subframes=2, tolerance_deg=tol)
        key_frames = np.array([kp.co[0] for kp in curves(cam)[0].keyframe_points])
        assert np.isin(frames.astype(np.float32), key_frames).all()
        assert np.diff(key_frames).min() > 0.01
        assert max(errors_deg(cam)) < 0.01 if tol == 0 else max(errors_deg(cam)) <= 0.01 + 1e-5
        assert cam.qflight.last_keys == len(key_frames)


@pytest.mark.parametrize("tol", [0.0, 0.05])
def test_bulk_evaluation_is_blenders_own_evaluation(cam, tol):
    # The measurement reads Blender's evaluation in bulk: the very numbers fcurve.evaluate gives,
    # at every check time of the bake (8 a frame) and in between.
    run("bake", cam, tolerance_deg=tol)
    fcs = [curves(cam)[i] for i in range(4)]
    t = np.union1d(np.arange(1.0, 97.0 + 1e-9, 1 / 8), np.random.default_rng(1).uniform(-3, 100, 500))
    values = anim_curves.evaluate_bulk(fcs, t)
    direct = np.array([list(map(fc.evaluate, t.tolist())) for fc in fcs]).T
    assert np.array_equal(values, direct)


@pytest.mark.parametrize("start", [9000, 60000])
def test_a_sparse_bake_far_from_frame_zero_stays_within_its_tolerance(registered, start):
    # Far from frame 0, float32 frames are coarse (1/1024 of a frame at 9,000, 1/256 at 60,000):
    # Blender's frame cubics are no longer the fit's straight lines, and the keys must still be
    # within the tolerance on what Blender plays.
    base = gimbal_dive()
    far = SimpleNamespace(frames=np.asarray(base.frames, dtype=float) + start, quaternions=base.quaternions,
                          locations=base.locations)
    cam = keyed_camera(flight=far)
    assert run("capture_keys", cam) == {"FINISHED"}
    assert run("bake", cam, tolerance_deg=0.01) == {"FINISHED"}
    f_err, d_err = errors_deg(cam)
    assert f_err <= 0.01, f_err
    assert cam.qflight.last_error_deg == pytest.approx(f_err, abs=1e-5)
    assert len(curves(cam)[0].keyframe_points) < 97 / 3


@pytest.mark.parametrize("start, step", [(200_000, 64), (500_000, 32)])
def test_keys_blender_plays_above_the_tolerance_are_said(registered, capfd, start, step):
    # At frame 500,000 Blender keeps times to 1/32 of a frame: no keys hold this dive within 0.01°,
    # and the bake says so, with the figure Blender's own evaluation of the keys it kept gives
    # (at 200,000 the tighter second fit plays farther off than the first, which is kept).
    base = gimbal_dive()
    far = SimpleNamespace(frames=np.asarray(base.frames, dtype=float) + start, quaternions=base.quaternions,
                          locations=base.locations)
    cam = keyed_camera(flight=far)
    assert run("capture_keys", cam) == {"FINISHED"}
    capfd.readouterr()
    assert run("bake", cam, tolerance_deg=0.01) == {"FINISHED"}
    f_err, _ = errors_deg(cam)
    assert f_err > 0.01 and cam.qflight.last_error_deg == pytest.approx(f_err, abs=1e-5)
    out = capfd.readouterr().out
    assert f"Blender plays the keys up to {f_err:.4f}° off, above the 0.01° tolerance: at frame {start + 97} " \
           f"Blender keeps times to 1/{step} of a frame" in out
    assert run("bake", cam, tolerance_deg=0.0) == {"FINISHED"}      # keys at every frame: the same reason
    f_err, _ = errors_deg(cam)
    out = capfd.readouterr().out
    if f_err > 0.01:
        assert f"Blender plays the keys up to {f_err:.4f}° off the exact curve: at frame {start + 97} Blender keeps " \
               f"times to 1/{step} of a frame; keys nearer frame 0 keep it" in out, out
    else:
        assert "off the exact curve" not in out


def test_two_key_poses_a_frame_apart_bake_sparse_without_a_refit(registered, capfd):
    # Two samples only: every sample is a key, so there is nothing a tighter fit could change;
    # a big turn in one frame plays a little off between them, and the bake says how far.
    cam = bpy.data.objects.new("Two", bpy.data.cameras.new("Two"))
    bpy.context.scene.collection.objects.link(cam)
    keyframes.key_property(cam, "rotation_euler", [1, 2], [(0.0, 0.0, 0.0), (1.6, 0.0, 0.0)])
    assert run("capture_keys", cam) == {"FINISHED"}
    assert run("bake", cam, tolerance_deg=0.01) == {"FINISHED"}
    f_err, _ = errors_deg(cam)
    assert cam.qflight.last_error_deg == pytest.approx(f_err, abs=1e-5)
    assert len(curves(cam)[0].keyframe_points) == 2
    out = capfd.readouterr().out
    assert (f"Blender plays the keys up to {f_err:.4f}° off, above the 0.01° tolerance" in out) == (f_err > 0.01)


@pytest.mark.parametrize("tol", [0.0, 0.05])
def test_the_measured_error_is_that_of_the_curves_blender_holds(cam, tol):
    # The bake reads back only the handles (fcurve.update() realigns them) and takes the key
    # frames, values and interpolation as it wrote them: Blender must hold those bit for bit, and
    # the figure must be the one Blender's own evaluation of the whole stored curves gives. A
    # curve whose key count is not as written (a key merged) is read back whole.
    from addon.blender.animation.target import Target
    from addon.blender.bake import rotation_keys as rk
    from addon.operation_options import BakeOptions
    frames, quats = poses(cam)
    request = BakeOptions(method="SQUAD", tolerance_deg=tol)
    t = core.sample_grid(frames, 1)
    plan, error = rk.bake_rotation(Target(cam), core.Flight(quats, frames, "SQUAD"), t, request)
    fcs = [curves(cam)[i] for i in range(4)]
    for i, fc in enumerate(fcs):
        kp = fc.keyframe_points
        co, ipo = np.empty(2 * len(kp), dtype=np.float32), np.empty(len(kp), dtype=np.int32)
        kp.foreach_get("co", co)
        kp.foreach_get("interpolation", ipo)
        assert np.array_equal(co[0::2], plan.keys.x.astype(np.float32))
        assert np.array_equal(co[1::2], plan.keys.y[:, i].astype(np.float32))
        assert (ipo == keyframes.INTERPOLATION_VALUES["BEZIER"]).all()
    direct = np.array([list(map(fc.evaluate, plan.tc.tolist())) for fc in fcs]).T
    assert error == pytest.approx(np.degrees(core.angle_between(direct, plan.qc)).max(), rel=1e-12)
    kp = fcs[2].keyframe_points
    kp.remove(kp[len(kp) // 2])
    fcs[2].update()
    direct = np.array([list(map(fc.evaluate, plan.tc.tolist())) for fc in fcs]).T
    merged = np.degrees(core.angle_between(direct, plan.qc)).max()
    assert merged > error + 1e-3 and rk.measure_error_deg(Target(cam), plan) == pytest.approx(merged, rel=1e-12)


@pytest.mark.parametrize("n", [9, 67_585, 80_001])
def test_the_worst_samples_are_those_a_full_partition_finds(n):
    # The measure's candidates for the largest error: the 33 least closeness values, found among
    # blocks with the least minima; a NaN (a zero-length held quaternion) hides no value.
    from addon.blender.bake import rotation_keys as rk
    rng = np.random.default_rng(n)
    for trial in range(20):
        v = np.round(rng.random(n), 3 if trial % 2 else 12)
        v[rng.integers(0, n, 3)] = np.nan
        v[rng.integers(0, n)] = -1.0
        k = min(32, n - 1)
        got = np.sort(v[rk._least(v)])
        assert np.array_equal(got, np.sort(v[np.argpartition(v, k)[:k + 1]]), equal_nan=True)
