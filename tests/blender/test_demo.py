"""`make demo`'s job: the gimbal dive sampled by each method, Blender's own included."""

import bpy
import numpy as np

from addon import core
from addon.cli import speed_table as demo
from addon.blender.compare.native import euler_keys, native_orientations
from addon.samples.flights import gimbal_dive


def test_gimbal_dive_keys_pass_through_gimbal_lock():
    flight = gimbal_dive()
    roll = np.degrees(core.to_euler(flight.quaternions, "XYZ"))[:, 1]
    assert np.isclose(np.abs(roll), 90, atol=1e-6).any()
    # and Blender's keying splits the locked key's other two angles its own way
    e = np.degrees(euler_keys(flight.quaternions, "XYZ"))
    assert e[2, 2] == 0.0 and not np.isclose(e[2, 0], 60)


def test_native_curves_pass_through_the_key_poses():
    flight = gimbal_dive()
    for mode in ("XYZ", "QUATERNION"):
        q = native_orientations(flight.frames, flight.quaternions, flight.frames, mode)
        assert np.all(core.angle_between(q, flight.quaternions) < 1e-5), mode
    assert len(bpy.data.objects) == 0 and len(bpy.data.actions) == 0      # temporary data removed


def test_native_euler_differs_from_quaternion_paths_between_keys():
    flight = gimbal_dive()
    t = np.arange(1, 97.01, 0.5)
    euler = native_orientations(flight.frames, flight.quaternions, t, "XYZ")
    squad = core.sample(flight.quaternions, flight.frames, t, "SQUAD")
    assert np.degrees(core.angle_between(euler, squad)).max() > 5


def test_demo_table(capsys):
    assert demo.main() == 0
    out = capsys.readouterr().out
    for name in ("SLERP (Quaternion Flight)", "SQUAD (Quaternion Flight)", "Euler XYZ (Blender)",
                 "Quaternion W/X/Y/Z (Blender)"):
        assert name in out
    flight, rows = demo.measure()
    by = {r["method"].split()[0]: r for r in rows}
    # SLERP's speed jumps at a key by the change of its arcs' angular velocities, computed
    # here with mathutils: 2·log(q_{i+1} q_i⁻¹)/h per arc, world frame.
    from mathutils import Quaternion
    keys = [Quaternion(q) for q in flight.quaternions]
    arcs = []
    for i in range(len(keys) - 1):
        d = keys[i + 1] @ keys[i].inverted()
        axis, angle = d.to_axis_angle()
        angle = angle if angle <= np.pi else angle - 2 * np.pi
        arcs.append(np.array(axis) * np.degrees(angle) / (flight.frames[i + 1] - flight.frames[i]))
    slerp_jumps = [np.linalg.norm(arcs[i + 1] - arcs[i]) for i in range(len(arcs) - 1)]
    assert np.isclose(by["SLERP"]["key_jump"], max(slerp_jumps), rtol=1e-3)
    for smooth in ("SQUAD", "Euler", "Quaternion"):                 # C1 curves: no jump at keys
        assert by[smooth]["key_jump"] < 0.01, smooth
    assert by["Euler"]["gimbal_frames"] > by["SQUAD"]["gimbal_frames"]
    # Blender's locked-key split sends the Euler curves on a detour: the camera whips round
    assert by["Euler"]["peak"] >= 2 * by["SQUAD"]["peak"]
    assert by["Euler"]["mean"] > 1.2 * by["SQUAD"]["mean"]           # it travels farther


def test_the_slerp_peak_is_one_frame_in_compare_measure_and_the_demo(registered):
    """SLERP turns at one rate for a whole segment: Compare (Blender's float32 evaluation of its twin),
    Measure (the key poses re-interpolated) and the demo's table name the same peak frame: the first
    of the fastest segment's plateau, which the test finds in its own numpy from the key poses."""
    from addon.samples.scenes import build_sample
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    with bpy.context.temp_override(active_object=cam, object=cam, selected_objects=[cam]):
        assert bpy.ops.qflight.compare("EXEC_DEFAULT", subframes=4) == {"FINISHED"}
        assert bpy.ops.qflight.measure("EXEC_DEFAULT", method="SLERP", samples_per_frame=4) == {"FINISHED"}
    import json
    import re
    compared = json.loads(cam.qflight.comparison)["twins"]["SLERP"]["peak_speed_frame"]
    measured = float(re.search(r"at frame ([\d.]+)", cam.qflight.last_report).group(1))
    _, rows = demo.measure()
    table = next(r for r in rows if r["method"].startswith("SLERP"))["peak_frame"]
    flight = gimbal_dive()                          # own numpy: each arc's rate, angle over duration
    q, kf = flight.quaternions, flight.frames
    arc = np.degrees(2 * np.arccos(np.clip(np.abs(np.sum(q[1:] * q[:-1], axis=1)), 0, 1))) / np.diff(kf)
    fastest = int(np.argmax(arc))
    assert compared == measured == table == kf[fastest]
