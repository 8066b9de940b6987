"""qflight.measure, headless: reads keyed rotations in every mode, reports, refuses bad input."""

import re

import bpy
import numpy as np
import pytest
from mathutils import Euler, Quaternion

from addon import core
from addon.blender.animation.curves import keyed_rotations
from addon.blender.animation.actions import object_fcurves
from addon.blender.animation.target import Target
from figures_oracle import angle_deg, depsgraph_samples, own_grid

KEY_FRAMES = [1, 13, 30, 42]
# the key poses built and converted with mathutils (the oracle), never with the add-on's math
POSES = np.array([tuple(Euler(np.radians(e), "XYZ").to_quaternion())
                  for e in ((80, 5, 0), (70, 30, 45), (60, 80, 100), (85, 20, 160))])
MODES = list(core.ORDERS) + ["QUATERNION", "AXIS_ANGLE"]


def keyed_object(mode, poses=POSES, frames=KEY_FRAMES, name="Cam"):
    obj = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = mode
    for f, q in zip(frames, poses):
        if mode == "QUATERNION":
            obj.rotation_quaternion = tuple(q)
            obj.keyframe_insert("rotation_quaternion", frame=f)
        elif mode == "AXIS_ANGLE":
            axis, angle = Quaternion(tuple(q)).to_axis_angle()
            obj.rotation_axis_angle = (angle, *axis)
            obj.keyframe_insert("rotation_axis_angle", frame=f)
        else:
            obj.rotation_euler = Quaternion(tuple(q)).to_euler(mode)
            obj.keyframe_insert("rotation_euler", frame=f)
    return obj


def run_measure(obj, **kw):
    with bpy.context.temp_override(active_object=obj, object=obj):
        return bpy.ops.qflight.measure("EXEC_DEFAULT", **kw)


@pytest.mark.parametrize("mode", MODES)
def test_keyed_rotations_in_every_mode(mode):
    obj = keyed_object(mode)
    frames, quats = keyed_rotations(Target(obj))
    assert np.array_equal(frames, KEY_FRAMES)
    # mathutils: the angle between what was read and what was keyed (float32 keys)
    angles = [Quaternion(tuple(a)).rotation_difference(Quaternion(tuple(b))).angle for a, b in zip(quats, POSES)]
    assert max(min(a, 2 * np.pi - a) for a in angles) < 1e-5


def reported(obj):
    """(peak, peak frame, mean, largest key jump) as the operator printed them."""
    m = re.fullmatch(r"(\w+) through (\d+) keys: peak ([\d.]+)°/frame at frame ([\d.]+), mean ([\d.]+)°/frame, "
                     r"largest speed jump at a key ([\d.]+)°/frame", obj.qflight.last_report)
    assert m, obj.qflight.last_report
    return tuple(float(g) for g in m.groups()[2:])


def keyed_quaternions(obj):
    """The keyed Euler values as mathutils quaternions, read straight from the keys."""
    fcs = sorted((fc for fc in object_fcurves(obj) if fc.data_path == "rotation_euler"), key=lambda f: f.array_index)
    values = np.array([[kp.co[1] for kp in fc.keyframe_points] for fc in fcs]).T
    return [Euler(tuple(v), obj.rotation_mode).to_quaternion() for v in values]


def test_slerp_figures_against_mathutils(registered):
    # SLERP turns at a constant rate on each segment: angle / duration, and the jump
    # at a key is the change of that angular velocity (world frame).
    obj = keyed_object("XYZ")
    assert run_measure(obj, method="SLERP", samples_per_frame=2) == {"FINISHED"}
    check_slerp_report(obj, keyed_quaternions(obj))


def test_measure_reads_what_blender_evaluates_at_the_keys(registered):
    """A driver turns the Z angle too: Measure reads the rotation Blender evaluates at each
    rotation key (the whole stack), not the keyed curves alone."""
    obj = keyed_object("XYZ")
    drv = obj.driver_add("rotation_euler", 2).driver
    drv.type, drv.expression = "SCRIPTED", "frame * 0.05"
    assert run_measure(obj, method="SLERP", samples_per_frame=2) == {"FINISHED"}
    sc = bpy.context.scene
    evaluated = []
    for f in KEY_FRAMES:                                   # mathutils on the depsgraph's own local matrix
        sc.frame_set(f)
        evaluated.append(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).matrix_basis.to_quaternion())
    assert max(a.rotation_difference(b).angle for a, b in zip(evaluated, keyed_quaternions(obj))) > 0.5
    check_slerp_report(obj, evaluated)


def check_slerp_report(obj, q):
    """The operator's SLERP figures equal the segment rates of the key rotations ``q`` (mathutils)."""
    dt = np.diff(KEY_FRAMES)
    omega = []
    for a, b, d in zip(q[:-1], q[1:], dt):
        axis, angle = (b @ a.inverted()).to_axis_angle()
        angle = angle if angle <= np.pi else angle - 2 * np.pi
        omega.append(np.degrees(np.array(axis) * angle / d))
    speeds = np.linalg.norm(omega, axis=1)
    peak, frame, mean, jump = reported(obj)
    assert peak == pytest.approx(speeds.max(), abs=0.006)
    assert KEY_FRAMES[int(np.argmax(speeds))] <= frame < KEY_FRAMES[int(np.argmax(speeds)) + 1]
    assert mean == pytest.approx((speeds * dt).sum() / dt.sum(), abs=0.006)
    assert jump == pytest.approx(np.linalg.norm(np.diff(omega, axis=0), axis=1).max(), abs=0.002)
    assert jump > 0.5


def own_squad(q, key_times, times):
    """Shoemake's SQUAD with the C1-in-time tangents of addon/core/squad.py's docstring
    (ω_i = (L_{i-1} + L_i) / (h_{i-1} + h_i), ω = L/h at the ends), written here with
    mathutils (exponential maps and slerp): the test's own curve, none of the add-on's math."""
    kt = np.asarray(key_times, dtype=np.float64)
    h = np.diff(kt)
    L = [np.array((a.inverted() @ b).to_exponential_map()) for a, b in zip(q[:-1], q[1:])]
    w = [L[0] / h[0]] + [(L[i - 1] + L[i]) / (h[i - 1] + h[i]) for i in range(1, len(L))] + [L[-1] / h[-1]]
    a = [q[i] @ Quaternion((w[i] * h[i] - L[i]) / 2) for i in range(len(L))]
    b = [q[i + 1] @ Quaternion((L[i] - w[i + 1] * h[i]) / 2) for i in range(len(L))]
    out = []
    for t in times:
        i = min(int(np.searchsorted(kt, t, side="right")) - 1, len(L) - 1)
        u = (t - kt[i]) / h[i]
        out.append(q[i].slerp(q[i + 1], u).slerp(a[i].slerp(b[i], u), 2 * u * (1 - u)))
    return out


def test_squad_figures_against_the_tests_own_squad_and_blenders_evaluation_of_its_bake(registered):
    # The test's own SQUAD of the keys, and the SQUAD bake of the same keys evaluated by
    # the depsgraph, both measured here.
    obj = keyed_object("XYZ")
    assert run_measure(obj, method="SQUAD", samples_per_frame=4) == {"FINISHED"}
    copy = keyed_object("XYZ", name="Baked")
    with bpy.context.temp_override(active_object=copy, object=copy, selected_objects=[copy]):
        assert bpy.ops.qflight.capture_keys("EXEC_DEFAULT") == {"FINISHED"}
        assert bpy.ops.qflight.bake("EXEC_DEFAULT", method="SQUAD", subframes=4, tolerance_deg=0.0) == {"FINISHED"}
    t = own_grid(KEY_FRAMES, 4)
    m, _ = depsgraph_samples(copy, t)
    speed = angle_deg(m[:-1], m[1:]) / np.diff(t)
    peak, frame, mean, jump = reported(obj)
    assert peak == pytest.approx(speed.max(), abs=0.01)
    assert mean == pytest.approx(speed.mean(), abs=0.01)
    assert jump <= 0.003                                    # SQUAD is C1 at its keys
    q = keyed_quaternions(obj)
    for i in range(1, len(q)):
        q[i].make_compatible(q[i - 1])
    ours = own_squad(q, KEY_FRAMES, t)
    own_speed = np.degrees([x.rotation_difference(y).angle for x, y in zip(ours[:-1], ours[1:])]) / np.diff(t)
    assert peak == pytest.approx(own_speed.max(), abs=0.006)
    assert mean == pytest.approx(own_speed.mean(), abs=0.006)
    assert np.allclose(speed, own_speed, atol=0.01)         # the bake is that curve too


def test_defaults_to_the_objects_method(registered):
    obj = keyed_object("QUATERNION")
    obj.qflight.method = "SLERP"
    run_measure(obj)
    assert obj.qflight.last_report.startswith("SLERP")


def test_no_active_object_fails_poll(registered):
    with bpy.context.temp_override(active_object=None, object=None):
        assert not bpy.ops.qflight.measure.poll()
        with pytest.raises(RuntimeError, match="context is incorrect|No active object"):
            bpy.ops.qflight.measure()


def test_object_without_keys_is_refused_and_unchanged(registered):
    obj = bpy.data.objects.new("Empty", None)
    bpy.context.scene.collection.objects.link(obj)
    obj.qflight.last_report = "earlier"
    with pytest.raises(RuntimeError, match="'Empty' has 0 rotation keys: key its rotation at two or more frames"):
        run_measure(obj)
    assert obj.qflight.last_report == "earlier" and obj.animation_data is None


def test_one_key_is_refused(registered):
    obj = keyed_object("XYZ", POSES[:1], KEY_FRAMES[:1])
    with pytest.raises(RuntimeError, match="has 1 rotation key: key its rotation at two"):
        run_measure(obj)


def test_zero_quaternion_key_is_named(registered):
    obj = keyed_object("QUATERNION")
    for fc in object_fcurves(obj):
        fc.keyframe_points[1].co[1] = 0.0          # the key at frame 13 becomes (0, 0, 0, 0)
        fc.update()
    with pytest.raises(RuntimeError, match="rotation_quaternion key at frame 13 has a zero quaternion"):
        run_measure(obj)
