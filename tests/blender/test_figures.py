"""Every figure of a comparison against the test's own measurement of each twin.

The oracle (figures_oracle) samples the depsgraph's world matrices on its own grid
and measures them with its own numpy; the product's record must say the same, for
every twin, on the gimbal sample and on a flight built here (parented, uneven and
fractional key times, negative frames, another Euler order).
"""

import csv
import json

import bpy
import numpy as np
import pytest

from addon.blender.animation import actions
from addon.blender.animation import keyframes
from addon.blender.compare import twins as twin_lib
from addon.blender.animation import depsgraph
from addon.blender.output import report_inputs
from addon.core import verdicts
from addon.samples.scenes import build_sample
from addon.blender.animation.target import Target
from figures_oracle import angle_deg, depsgraph_samples, figures
from flight_scene import run

SCALARS = ("peak_speed_deg_per_frame", "mean_speed_deg_per_frame", "rms_acceleration_deg_per_frame2",
           "travelled_deg", "geodesic_key_to_key_deg", "travel_ratio", "max_deviation_from_squad_deg",
           "mean_deviation_from_squad_deg", "max_euler_channel_step_deg", "min_quaternion_norm")


def gimbal_sample():
    _, cam = build_sample("gimbal_dive", bpy.context.scene)
    return cam, "XYZ"


def own_flight():
    """A camera under a turned parent, keyed in Euler ZXY at uneven, fractional and
    negative frames, with a roll through the ZXY lock (X = 90°)."""
    rig = bpy.data.objects.new("Rig", None)
    bpy.context.scene.collection.objects.link(rig)
    rig.rotation_euler = (0.3, -0.2, 0.8)
    rig.location = (2, 1, 0)
    cam = bpy.data.objects.new("Own", bpy.data.cameras.new("Own"))
    bpy.context.scene.collection.objects.link(cam)
    cam.parent = rig
    cam.rotation_mode = "ZXY"
    frames = [-6, 3.5, 11, 30, 37]
    deg = [(10, 0, 0), (60, 20, 45), (88, -30, 100), (40, 60, 170), (0, 20, 200)]
    keyframes.key_property(cam, "rotation_euler", frames, np.radians(deg))
    keyframes.key_property(cam, "location", frames, [(0, 0, 0), (1, 2, 0), (3, 2, 1), (4, 0, 1), (5, -1, 2)])
    run("capture_keys", cam)
    return cam, "ZXY"


FLIGHTS = {"gimbal_sample": gimbal_sample, "own_flight": own_flight}


def compared(make, **kw):
    cam, order = make()
    bpy.context.scene.frame_set(5)
    assert run("compare", cam, euler_order=order, **kw) == {"FINISHED"}
    assert bpy.context.scene.frame_current == 5                   # the current frame is put back
    return cam, order, json.loads(cam.qflight.comparison), twin_lib.twins_of(cam.name)


# What docs/compare.md promises: "within the margin (default 5°) of ±90°", "Verdicts mention
# jumps above 0.05°/frame". The test's own values, not the product's constants.
DEFAULT_MARGIN_DEG, JUMP_MENTIONED = 5.0, 0.05


# The frames each flight was keyed at (the sample's definition; own_flight's list above)
KEY_TIMES = {"gimbal_sample": [1.0, 25.0, 49.0, 73.0, 97.0], "own_flight": [-6.0, 3.5, 11.0, 30.0, 37.0]}


@pytest.fixture(params=list(FLIGHTS))
def comparison(request, registered):
    cam, order, doc, twins = compared(FLIGHTS[request.param])
    kf = KEY_TIMES[request.param]
    assert doc["key_frames"] == pytest.approx(kf, abs=1e-6)
    assert doc["gimbal_margin_deg"] == DEFAULT_MARGIN_DEG and doc["samples_per_frame"] == 4   # the defaults
    sub = 4
    ref = figures(twins["SQUAD"], kf, sub, order=order)["matrices"]
    own = {k: figures(tw, kf, sub, ref, order, DEFAULT_MARGIN_DEG, norms=(k == "QUATERNION"))
           for k, tw in twins.items()}
    return request.param, doc, own


def test_every_figure_of_every_twin(comparison):
    flight, doc, own = comparison
    assert list(doc["twins"]) == ["EULER", "QUATERNION", "SLERP", "SQUAD"]
    for kind, o in own.items():
        m = doc["twins"][kind]
        for key in SCALARS:
            assert (key in m) == (key in o), (flight, kind, key)
            if key in o:
                assert m[key] == pytest.approx(o[key], rel=1e-3, abs=2e-3), (flight, kind, key)
        # where the peak is: the interval starting there is the fastest (to noise, as SLERP is even)
        at = int(np.argmin(np.abs(o["times"] - m["peak_speed_frame"])))
        assert o["times"][at] == pytest.approx(m["peak_speed_frame"], abs=1e-6), (flight, kind)
        assert o["speeds"][at] == pytest.approx(o["peak_speed_deg_per_frame"], abs=2e-3), (flight, kind)
        assert m["key_velocity_jump_frames"] == doc["key_frames"][1:-1]
        assert np.allclose(m["key_velocity_jumps_deg_per_frame"], o["key_velocity_jumps_deg_per_frame"],
                           rtol=0.01, atol=0.003), (flight, kind)
        assert m["max_key_velocity_jump_deg_per_frame"] == pytest.approx(
            max(o["key_velocity_jumps_deg_per_frame"]), rel=0.01, abs=0.003)
        assert m["gimbal_frames"] == o["gimbal_frames"], (flight, kind)
        assert m["gimbal_frame_count"] == len(o["gimbal_frames"])


def test_the_figures_tell_the_twins_apart(comparison):
    """What the figures must show, measured by the test alone."""
    flight, doc, own = comparison
    jumps = {k: max(o["key_velocity_jumps_deg_per_frame"]) for k, o in own.items()}
    # Blender's Euler and quaternion Bezier curves are smooth at keys; SLERP kinks.
    assert jumps["EULER"] <= 0.003 and jumps["QUATERNION"] <= 0.003, jumps
    if flight == "gimbal_sample":
        assert 2.0 <= jumps["SLERP"] <= 5.0, jumps
    assert jumps["SLERP"] > 0.5 and jumps["SQUAD"] < jumps["SLERP"] / 10, jumps     # C1 against C0
    assert own["SLERP"]["travel_ratio"] == pytest.approx(1.0, abs=1e-4)      # geodesic arcs
    assert own["EULER"]["travel_ratio"] > 1.05                                  # the Euler detour
    assert own["EULER"]["rms_acceleration_deg_per_frame2"] > own["SQUAD"]["rms_acceleration_deg_per_frame2"]
    assert own["EULER"]["gimbal_frames"] and own["EULER"]["max_euler_channel_step_deg"] > 0.5
    assert own["QUATERNION"]["min_quaternion_norm"] < 0.99
    assert doc["twins"]["SQUAD"]["max_deviation_from_squad_deg"] < 1e-6        # the reference itself
    assert own["SLERP"]["mean_deviation_from_squad_deg"] > 0.5
    # mean and peak differ, so a column showing one for the other is caught
    for o in own.values():
        assert o["mean_speed_deg_per_frame"] < 0.95 * o["peak_speed_deg_per_frame"]


def test_verdicts_follow_the_figures(comparison):
    flight, doc, own = comparison
    for kind, m in doc["twins"].items():
        v, o = m["verdict"], own[kind]
        assert v.startswith({"EULER": "Euler", "QUATERNION": "Quaternion"}.get(kind, kind) + ":")
        assert f"peak speed {o['peak_speed_deg_per_frame']:.1f}°/frame" in v
        jump = max(o["key_velocity_jumps_deg_per_frame"])
        if jump > JUMP_MENTIONED + 0.003:
            assert f"speed jumps by up to {m['max_key_velocity_jump_deg_per_frame']:.2f}°/frame at keys" in v
        elif jump < JUMP_MENTIONED - 0.003:
            assert "no speed jumps at keys" in v and "speed jumps by" not in v, (kind, jump, v)
        # the thresholds are the product's; where the figure is clearly on one side, the
        # sentence must say so whatever they are
        assert ("farther than needed" in v) == (o["travel_ratio"] > verdicts.DETOUR_RATIO), (kind, v)
        if o["travel_ratio"] > 1.1:
            assert f"turns {100 * (m['travel_ratio'] - 1):.0f}% farther than needed" in v, (kind, v)
        elif o["travel_ratio"] < 1.001:
            assert "farther" not in v, (kind, v)
        assert ("near gimbal lock" in v) == (kind == "EULER" and bool(o["gimbal_frames"])), (kind, v)
        if kind == "EULER" and o["gimbal_frames"]:
            assert v.startswith(f"Euler: {len(o['gimbal_frames'])} frames near gimbal lock"), v
        norm = o.get("min_quaternion_norm", 1.0)
        assert ("|q| shrinks" in v) == (norm < verdicts.SHRUNK_NORM), (kind, v)
        if norm < 0.98:
            assert f"|q| shrinks to {m['min_quaternion_norm']:.2f} between keys" in v, (kind, v)
        dev = o["max_deviation_from_squad_deg"]
        if dev > 0.5:
            assert f"up to {m['max_deviation_from_squad_deg']:.1f}° off the SQUAD path" in v, (kind, v)
        elif dev < 1e-6:
            assert "off the SQUAD path" not in v, (kind, v)
    g = doc["seed_claims"]["gimbal_lock"]
    assert g["peak_speed_ratio_euler_to_squad"] == pytest.approx(
        own["EULER"]["peak_speed_deg_per_frame"] / own["SQUAD"]["peak_speed_deg_per_frame"], rel=1e-3)
    assert g["euler_gimbal_frames"] == len(own["EULER"]["gimbal_frames"])


def test_export_remeasures_and_rederives_the_verdicts(registered, tmp_path):
    cam, order, doc, twins = compared(gimbal_sample)
    # The animator edits the SLERP twin after Compare: turn its last key poses further.
    for fc in actions.object_fcurves(twins["SLERP"]):
        if fc.data_path == "rotation_quaternion":
            co = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
            fc.keyframe_points.foreach_get("co", co)
            co[1::2][len(co) // 4:] *= 1.0 + 0.3 * fc.array_index
            fc.keyframe_points.foreach_set("co", co)
            fc.update()
    base = tmp_path / "flight"
    assert run("export_metrics", cam, filepath=str(base) + ".json", plots=False) == {"FINISHED"}
    data = json.loads((tmp_path / "flight.json").read_text())
    own = figures(twins["SLERP"], doc["key_frames"], doc["samples_per_frame"], order=order)
    m = data["twins"]["SLERP"]
    assert m["peak_speed_deg_per_frame"] == pytest.approx(own["peak_speed_deg_per_frame"], rel=1e-3)
    assert m["peak_speed_deg_per_frame"] > doc["twins"]["SLERP"]["peak_speed_deg_per_frame"] + 1
    assert f"peak speed {own['peak_speed_deg_per_frame']:.1f}°/frame" in m["verdict"]
    assert m["verdict"] != doc["twins"]["SLERP"]["verdict"]
    assert json.loads(cam.qflight.comparison)["twins"] == data["twins"]        # the panel shows the same
    rows = {r["twin"]: r for r in csv.DictReader(open(tmp_path / "flight.csv"))}
    for kind, mk in data["twins"].items():
        assert rows[kind]["verdict"] == mk["verdict"]
        assert float(rows[kind]["mean_speed_deg_per_frame"]) == pytest.approx(mk["mean_speed_deg_per_frame"])
        assert float(rows[kind]["max_key_velocity_jump_deg_per_frame"]) == pytest.approx(
            mk["max_key_velocity_jump_deg_per_frame"])


def test_twins_keep_the_key_poses_in_world_space(registered):
    cam, order, doc, twins = compared(own_flight)
    src, _ = depsgraph_samples(cam, doc["key_frames"])
    for kind, tw in twins.items():
        m, _ = depsgraph_samples(tw, doc["key_frames"])
        assert angle_deg(src, m).max() < 0.01, kind


def test_world_reader_with_and_without_a_shared_collection(registered):
    cam, _ = own_flight()
    other = bpy.data.collections.new("Other")
    bpy.context.scene.collection.children.link(other)
    spin = bpy.data.objects.new("Spin", None)
    other.objects.link(spin)
    spin.rotation_mode = "AXIS_ANGLE"
    keyframes.key_property(spin, "rotation_axis_angle", [-6, 37], [(0.2, 0, 0.6, 0.8), (2.5, 0, 0.6, 0.8)])
    t = np.array([-6.0, -2.25, 0.0, 3.5, 20.125, 37.0])
    bpy.context.scene.frame_set(7, subframe=0.5)
    for objs in ([cam, spin], [cam, cam.parent]):                     # apart; together in the scene's
        got = depsgraph.evaluated_rotations([Target(o) for o in objs], t)
        assert bpy.context.scene.frame_current == 7 and bpy.context.scene.frame_subframe == pytest.approx(0.5)
        for o, (q, chan, path) in zip(objs, got):
            m, ch = depsgraph_samples(o, t)
            assert np.allclose(np.abs(np.einsum("ni,ni->n", q, q_of(m))), 1.0, atol=1e-6), o.name
            assert path == {"AXIS_ANGLE": "rotation_axis_angle", "ZXY": "rotation_euler"}.get(o.rotation_mode,
                                                                                              "rotation_euler")
            assert np.allclose(chan, ch, atol=1e-6), o.name


def q_of(m):
    """Quaternions of rotation matrices via mathutils (the test's oracle)."""
    from mathutils import Matrix
    return np.array([tuple(Matrix(r.tolist()).to_quaternion()) for r in m])


def test_per_frame_speeds_for_the_clip(registered):
    """The speed a clip frame shows: the world turn from half a frame before to half after."""
    cam, order, doc, twins = compared(gimbal_sample)
    frames, by_kind = report_inputs.frame_speeds(twins, 20, 30)
    assert frames.tolist() == list(range(20, 31))
    for kind, tw in twins.items():
        m, _ = depsgraph_samples(tw, np.arange(19.5, 31.0))
        own = angle_deg(m[:-1], m[1:])
        assert np.allclose(by_kind[kind], own, atol=2e-3), kind
        assert own.max() > 1.0


def test_per_frame_speeds_at_the_ends_of_the_key_range(registered):
    """At the first and last key the clip shows the speed the camera leaves or reaches the
    pose with (the window cut to the key range), not half of it; outside, it holds still."""
    cam, order, doc, twins = compared(gimbal_sample)
    k0, k1 = doc["key_frames"][0], doc["key_frames"][-1]
    frames, by_kind = report_inputs.frame_speeds(twins, int(k0) - 1, int(k0) + 1, (k0, k1))
    tail_frames, tail = report_inputs.frame_speeds(twins, int(k1) - 1, int(k1) + 1, (k0, k1))
    for kind, tw in twins.items():
        m, _ = depsgraph_samples(tw, np.array([k0, k0 + 0.5, k0 + 1.5, k1 - 1.5, k1 - 0.5, k1]))
        a = angle_deg(m[:-1], m[1:])
        assert by_kind[kind][0] == 0.0 and tail[kind][2] == 0.0, kind          # before / after the keys
        assert np.isclose(by_kind[kind][1], a[0] / 0.5, atol=2e-3), kind       # [k0, k0 + ½] per frame
        assert np.isclose(by_kind[kind][2], a[1], atol=2e-3), kind
        assert np.isclose(tail[kind][1], a[4] / 0.5, atol=2e-3), kind
        assert np.isclose(tail[kind][0], a[3], atol=2e-3), kind
