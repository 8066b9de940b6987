"""Spins past half a turn keep their count and direction: bake (keyed and constant speed, dense
and sparse), Compare's SLERP and SQUAD twins and their figures; the turn warnings, near the kept
limit too. Oracle: the depsgraph's world matrices before and after, and the test's own numpy
(signed steps about the spin axis, angles travelled)."""

import json
import math
import re

import bpy
import numpy as np
import pytest

from addon.blender.animation import keyframes
from addon.blender.compare import twins as twin_lib
from fidelity_oracle import assert_said
from flight_scene import run

AXIS = np.array([0.3, -0.2, 1.0]) / np.linalg.norm([0.3, -0.2, 1.0])
SPINS = {"spin360": ((0, 360), (1, 49)), "spin720": ((0, 360, 720), (1, 49, 97)),
         "step214": ((0, 214, 250), (1, 25, 49)), "back720": ((0, -720), (1, 49)),
         "fast720": ((0, 720, 1080), (1, 9, 13))}          # 90° a frame: Capture samples subframes


def spinning(mode, name, obj_name="Cam"):
    """A camera whose heading is keyed at SPINS[name] in ``mode``: Euler XYZ (the heading is Z, about
    world Z) or axis-angle (about AXIS). Returns (camera, world spin axis, key frames)."""
    degrees, frames = SPINS[name]
    cam = bpy.data.objects.new(obj_name, bpy.data.cameras.new(obj_name))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = mode
    if mode == "AXIS_ANGLE":
        values, path, axis = [(math.radians(d), *AXIS) for d in degrees], "rotation_axis_angle", AXIS
    else:
        values, path, axis = [(1.2, 0.0, math.radians(d)) for d in degrees], "rotation_euler", np.array([0, 0, 1.0])
    keyframes.key_property(cam, path, np.array(frames, float), np.array(values))
    return cam, axis, np.array(frames, float)


def world_quats(obj, times):
    sc = bpy.context.scene
    out = []
    for t in times:
        whole = math.floor(t)
        sc.frame_set(whole, subframe=t - whole)
        out.append(tuple(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).matrix_world.to_quaternion()))
    return np.array(out)


def signed_steps(q, axis):
    """Degrees turned about the world ``axis`` from each sample to the next (steps under 180°)."""
    conj = q[:-1] * np.array([1.0, -1, -1, -1])
    w = q[1:, 0] * conj[:, 0] - np.sum(q[1:, 1:] * conj[:, 1:], axis=1)
    v = (q[1:, :1] * conj[:, 1:] + conj[:, :1] * q[1:, 1:] + np.cross(q[1:, 1:], conj[:, 1:]))
    sign = np.where(w < 0, -1.0, 1.0)
    return np.degrees(2 * np.arctan2(sign * (v @ axis), sign * w))


def angle_deg(a, b):
    return np.degrees(2 * np.arccos(np.clip(np.abs(np.sum(a * b, axis=-1)), 0, 1)))


def assert_follows(obj, axis, frames, user_steps, times, keyed):
    """``obj`` turns the way the user's animation did: key poses kept (at the key times with Keyed
    timing, at the ends with Constant Speed), as far between keys within 1°, and onward at every step."""
    got = world_quats(obj, times)
    steps = signed_steps(got, axis)
    direction = np.sign(user_steps.sum())
    assert np.all(steps * direction > 0), f"turns back at {times[np.argmax(steps * direction <= 0)]}"
    if keyed:
        for a, b in zip(frames[:-1], frames[1:]):
            span = (times[:-1] >= a) & (times[:-1] < b)
            assert abs(steps[span].sum() - user_steps[span].sum()) < 1.0
    else:
        assert abs(steps.sum() - user_steps.sum()) < 1.0
    return got


@pytest.mark.parametrize("tolerance", [0.0, 0.01], ids=["dense", "sparse"])
@pytest.mark.parametrize("timing", ["KEYED", "CONSTANT_SPEED"])
@pytest.mark.parametrize("method", ["SLERP", "SQUAD"])
@pytest.mark.parametrize("name", list(SPINS))
@pytest.mark.parametrize("mode", ["XYZ", "AXIS_ANGLE"])
def test_a_spin_bakes_as_keyed(registered, capfd, mode, name, method, timing, tolerance):
    cam, axis, frames = spinning(mode, name)
    times = np.arange(frames[0], frames[-1] + 1e-9, 0.5 if name != "fast720" else 0.125)
    before = world_quats(cam, times)
    user = signed_steps(before, axis)
    capfd.readouterr()
    assert run("capture_keys", cam) == {"FINISHED"}
    assert run("bake", cam, method=method, timing=timing, tolerance_deg=tolerance) == {"FINISHED"}
    assert_said(capfd.readouterr().out, [])                       # nothing about a short way
    after = assert_follows(cam, axis, frames, user, times, timing == "KEYED")
    at = np.isin(times, frames) if timing == "KEYED" else np.isin(times, frames[[0, -1]])
    assert angle_deg(after[at], before[at]).max() < 0.01


@pytest.mark.parametrize("mode", ["XYZ", "AXIS_ANGLE"])
def test_compare_twins_and_figures_follow_the_spin(registered, mode):
    cam, axis, frames = spinning(mode, "spin720")
    times = np.arange(frames[0], frames[-1] + 1e-9, 0.5)
    user = signed_steps(world_quats(cam, times), axis)
    assert run("capture_keys", cam) == {"FINISHED"}
    assert run("compare", cam, euler_order="XYZ") == {"FINISHED"}
    twins = twin_lib.twins_of(cam.name)
    for kind in ("SLERP", "SQUAD"):
        assert_follows(twins[kind], axis, frames, user, times, keyed=True)
    figures = json.loads(cam.qflight.comparison)["twins"]
    for kind in ("SLERP", "SQUAD"):
        assert figures[kind]["user_turn_deg"] == pytest.approx(720, abs=1.0)
        assert figures[kind]["travelled_deg"] == pytest.approx(720, abs=1.0)
        assert figures[kind]["travel_ratio"] == pytest.approx(1.0, abs=0.005)
        assert "where the animation turns" not in figures[kind]["verdict"]
    # Blender's own quaternion curves through the same poses do not turn at all: said
    q = figures["QUATERNION"]
    assert q["travelled_deg"] < 1.0
    assert f"turns {q['travelled_deg']:.0f}° where the animation turns 720°" in q["verdict"]


def test_a_jump_is_no_turn(registered):
    # Constant keys: the heading jumps 214° at frame 25, which says no way round (the short way, as before)
    from addon.blender.animation.actions import object_fcurves
    cam, axis, frames = spinning("XYZ", "step214")
    for fc in object_fcurves(cam):
        for kp in fc.keyframe_points:
            kp.interpolation = "CONSTANT"
    assert run("capture_keys", cam) == {"FINISHED"}
    assert tuple(cam.qflight.keys[1].turn_vector) == (0.0, 0.0, 0.0)     # the 214° jump
    apart = angle_deg(*world_quats(cam, frames[:2])[:, None])            # the poses, as the depsgraph has them
    assert apart[0] < 180.0
    assert cam.qflight.keys[1].turn_deg == pytest.approx(apart[0], abs=0.01)   # one step, the short way


def travelled_deg(q):
    """Degrees travelled along the samples ``q`` (n, 4): every step's angle added up."""
    return angle_deg(q[1:], q[:-1]).sum()


def said_warnings(out):
    return [line.removeprefix("Warning: ") for line in out.splitlines() if line.startswith("Warning: ")]


def test_an_euler_detour_near_gimbal_lock_is_no_keyed_turn(registered, capfd):
    # The gimbal dive keyed in XYZ: Blender's Euler curves swing past 180° on one segment although no
    # channel's keys move by 180° there: the flight keeps the short way, and says how far the detour went
    from flight_scene import keyed_camera
    from addon.blender.animation.actions import object_fcurves
    cam = keyed_camera(mode="XYZ")
    euler = [fc for fc in object_fcurves(cam) if fc.data_path == "rotation_euler"]
    keys = np.array([[kp.co[1] for kp in fc.keyframe_points] for fc in euler])          # (3, K) radians
    frames = np.array([kp.co[0] for kp in euler[0].keyframe_points])
    assert np.abs(np.diff(keys, axis=1)).max() < math.pi                 # no channel keyed past half a turn
    times = np.arange(frames[0], frames[-1] + 1e-9, 0.125)
    q = world_quats(cam, times)
    at = np.searchsorted(times, frames)
    travel = np.array([travelled_deg(q[a:b + 1]) for a, b in zip(at[:-1], at[1:])])
    apart = angle_deg(q[at[1:]], q[at[:-1]])
    detour = np.flatnonzero(travel > 180.0)
    assert len(detour) == 1                                              # the segment into the gimbal lock
    i = detour[0]
    capfd.readouterr()
    assert run("capture_keys", cam) == {"FINISHED"}
    said = said_warnings(capfd.readouterr().out)
    assert len(said) == 1, said
    m = re.fullmatch(rf"the animation turns (\d+)° between frames {frames[i]:g} and {frames[i + 1]:g}: a key pose "
                     r"keeps only the short way \(the key poses are (\d+)° apart\); add a key pose in between if "
                     r"the long turn is meant", said[0])
    assert m, said[0]
    assert abs(int(m[1]) - travel[i]) <= 1.0 and abs(int(m[2]) - apart[i]) <= 1.0, (m[0], travel[i], apart[i])
    assert not any(any(p.turn_vector) for p in cam.qflight.keys)


def overshooting_turn(end_deg, travel_deg):
    """A camera keyed at heading (Euler Z) 0° at frame 1 and ``end_deg`` at frame 49 (tilted 1.2 rad about
    X), its Z curve overshooting the end key and coming back (a free left handle above it), raised until
    the curve travels ``travel_deg`` (bisection on Blender's own ``fcurve.evaluate``)."""
    from addon.blender.animation.actions import object_fcurves
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "XYZ"
    keyframes.key_property(cam, "rotation_euler", np.array([1.0, 49.0]),
                           np.array([(1.2, 0.0, 0.0), (1.2, 0.0, math.radians(end_deg))]))
    fc = next(f for f in object_fcurves(cam) if f.data_path == "rotation_euler" and f.array_index == 2)
    k0, k1 = fc.keyframe_points
    for kp in (k0, k1):
        kp.handle_left_type = kp.handle_right_type = "FREE"
    k0.handle_right = (17.0, 0.0)
    t = np.linspace(1.0, 49.0, 48 * 64 + 1)
    low, high = 0.0, 4.0
    for _ in range(40):
        k1.handle_left = (33.0, math.radians(end_deg) + 0.5 * (low + high))
        heading = np.degrees([fc.evaluate(x) for x in t])
        low, high = (0.5 * (low + high), high) if np.abs(np.diff(heading)).sum() < travel_deg else \
            (low, 0.5 * (low + high))
    return cam


# What each kind of turn says past the limit: (the turn's key headings, the warning with the travel and the turn)
NEAR_LIMIT = {
    "kept_spin": (360.0, r"the animation travels (\d+)° between frames 1 and 49, the flight turns (\d+)° the same "
                         r"way round \(about one axis\): add a key pose in between to follow it closer"),
    "short_way": (175.0, r"the animation turns (\d+)° between frames 1 and 49: a key pose keeps only the short way "
                         r"\(the key poses are (\d+)° apart\); add a key pose in between if the long turn is meant")}


@pytest.mark.parametrize("side", [-0.5, 0.5], ids=["inside", "outside"])
@pytest.mark.parametrize("kind", list(NEAR_LIMIT))
def test_a_turn_just_past_the_kept_limit_is_said_and_one_just_inside_is_not(registered, capfd, kind, side):
    """The flight keeps a turn the animation made when the two differ by at most 5° + 5 % of the animation's
    travel. The animation overshoots its end key and comes back, travelling half a degree less (inside)
    or more (outside) than that limit allows: Capture and Bake say so only outside, with the travel and
    the turn the test measures on the depsgraph (a 360° spin the keys encode; a 175° turn, the short way)."""
    end_deg, pattern = NEAR_LIMIT[kind]
    cam = overshooting_turn(end_deg, (end_deg + 5.0) / 0.95 + side)     # travel - turn = 5 + 5 % travel there
    times = np.arange(1.0, 49.0 + 1e-9, 0.125)
    steps = signed_steps(world_quats(cam, times), np.array([0.0, 0.0, 1.0]))
    travel, turn = np.abs(steps).sum(), abs(steps.sum())
    past = travel - turn - (5.0 + 0.05 * travel)
    assert 0.3 < past * np.sign(side) < 0.7, (travel, turn)            # just inside / just outside
    capfd.readouterr()
    assert run("capture_keys", cam) == {"FINISHED"}
    captured = said_warnings(capfd.readouterr().out)
    assert run("bake", cam, method="SLERP", timing="KEYED") == {"FINISHED"}
    baked = said_warnings(capfd.readouterr().out)
    if side < 0:
        assert captured == [] and baked == []
    else:
        assert captured == baked and len(captured) == 1, (captured, baked)
        m = re.fullmatch(pattern, captured[0])
        assert m, captured[0]
        assert abs(int(m[1]) - travel) <= 1.0 and abs(int(m[2]) - turn) <= 1.0, (m[0], travel, turn)
    flight = signed_steps(world_quats(cam, times), np.array([0.0, 0.0, 1.0]))
    assert abs(flight.sum()) == pytest.approx(turn, abs=0.1)             # the flight turns what the test measured
    assert np.abs(flight).sum() == pytest.approx(turn, abs=0.1)          # onward, without the overshoot


def test_a_pose_added_inside_a_spin_keeps_no_stale_turn(registered):
    cam, axis, frames = spinning("XYZ", "spin720")
    assert run("capture_keys", cam) == {"FINISHED"}
    cam.rotation_euler = (1.2, 0.0, math.radians(90))
    assert run("add_key", cam, frame=25.0) == {"FINISHED"}
    turns = [np.degrees(np.linalg.norm(p.turn_vector)) for p in sorted(cam.qflight.keys, key=lambda p: p.frame)]
    assert turns == pytest.approx([0, 0, 0, 360], abs=1e-3)        # 25 and 49 measured nothing; 97 still 360°


def test_warnings_say_what_the_flight_keeps():
    from addon.blender.poses.key_list import turn_warnings
    q = np.array([[1.0, 0, 0, 0], [1.0, 0, 0, 0]])
    spin = np.array([[0, 0, 0], [0, 0, 2 * np.pi]])
    assert turn_warnings([1, 49], [0, 361], q, spin) == []                          # kept: nothing to say
    assert turn_warnings([1, 49], [0, 500], q, spin) == [
        "the animation travels 500° between frames 1 and 49, the flight turns 360° the same way round (about one "
        "axis): add a key pose in between to follow it closer"]
    assert turn_warnings([1, 49], [0, 361], q, np.zeros((2, 3))) == [
        "the animation turns 361° between frames 1 and 49: a key pose keeps only the short way (the key poses are "
        "0° apart); add a key pose in between if the long turn is meant"]


def test_measure_flight_follows_the_captured_spin(registered, capfd):
    cam, axis, frames = spinning("XYZ", "spin720")
    assert run("capture_keys", cam) == {"FINISHED"}
    capfd.readouterr()
    with bpy.context.temp_override(active_object=cam, object=cam):
        assert bpy.ops.qflight.measure("EXEC_DEFAULT", method="SLERP", samples_per_frame=2) == {"FINISHED"}
    said = capfd.readouterr().out
    degrees, _ = SPINS["spin720"]
    speed = abs(degrees[-1] - degrees[0]) / (frames[-1] - frames[0])          # the keyed spin, evenly
    assert f"peak {speed:.2f}°/frame" in said and f"mean {speed:.2f}°/frame" in said


def test_flight_tab_lists_kept_turns_and_flips(registered):
    from layout_recorder import draw_panel
    from addon.ui.panel import QFLIGHT_PT_flight
    from test_flips import flipped
    cam, axis, frames = spinning("XYZ", "spin720")
    assert run("capture_keys", cam) == {"FINISHED"}
    tab = draw_panel(QFLIGHT_PT_flight, cam)
    rows = [i.text for i in tab.items if i.kind == "label" and any(lay.kind == "list_item" for lay in i.layout.chain())]
    assert [r for r in rows if r.startswith("turns")] == ["turns 360°", "turns 360°"]
    assert "qflight.fix_flips" not in tab.operators()                 # Euler keys: nothing to fix
    obj = flipped()
    assert run("capture_keys", obj) == {"FINISHED"}
    tab = draw_panel(QFLIGHT_PT_flight, obj)
    rows = [i for i in tab.items if i.kind == "label" and any(lay.kind == "list_item" for lay in i.layout.chain())]
    assert [(i.text, i.icon) for i in rows if i.text == "flip"] == [("flip", "ERROR")]
    assert tab.operators()["qflight.fix_flips"][0].enabled


def test_compare_slerp_and_squad_twins_differ_on_an_uneven_spin(registered):
    """On the 214° step then a 36° one (uneven), the SLERP twin turns at one rate per segment (the test's
    own signed steps about the spin axis), the SQUAD twin does not, and both keep the user's turn."""
    cam, axis, frames = spinning("XYZ", "step214")
    times = np.arange(frames[0], frames[-1] + 1e-9, 0.5)
    user = signed_steps(world_quats(cam, times), axis)
    assert run("capture_keys", cam) == {"FINISHED"}
    assert run("compare", cam, euler_order="XYZ") == {"FINISHED"}
    twins = twin_lib.twins_of(cam.name)
    slerp = signed_steps(assert_follows(twins["SLERP"], axis, frames, user, times, keyed=True), axis)
    squad = signed_steps(assert_follows(twins["SQUAD"], axis, frames, user, times, keyed=True), axis)
    for a, b in zip(frames[:-1], frames[1:]):
        span = (times[:-1] >= a) & (times[:-1] < b)
        assert np.ptp(slerp[span]) < 0.01                              # SLERP: one rate a segment
    assert np.abs(slerp - squad).max() > 0.5                           # SQUAD eases across the key


def test_squad_swinging_a_long_turn_a_revolution_off_is_said(registered, capfd):
    # Spins of 2.1-2.6 revolutions, each about another Euler axis, 48 frames apart (LINEAR
    # keys: one axis a segment): SQUAD's tangents swing the middle one far past its 911°. The
    # bake says so, with what Blender's curves of it travel (the test's own integration at 8 a
    # frame) against the spin the user keyed; SLERP travels the spin and says nothing.
    degrees = [(30, 24, 57), (30, 795, 57), (-881, 795, 57), (-881, 795, -930)]
    frames = np.array([1.0, 49, 97, 145])
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    keyframes.key_property(cam, "rotation_euler", frames, np.radians(degrees))
    from addon.blender.animation import actions
    for fc in actions.object_fcurves(cam):
        for kp in fc.keyframe_points:
            kp.interpolation = "LINEAR"
    assert run("capture_keys", cam) == {"FINISHED"}
    t = np.arange(49.0, 97.0 + 1e-9, 1 / 8)
    for method in ("SQUAD", "SLERP"):
        capfd.readouterr()
        assert run("bake", cam, method=method) == {"FINISHED"}
        said = [w for w in said_warnings(capfd.readouterr().out) if w.startswith("SQUAD turns")]
        curves = {fc.array_index: fc for fc in actions.object_fcurves(cam) if fc.data_path == "rotation_quaternion"}
        held = np.array([[curves[i].evaluate(f) for i in range(4)] for f in t])
        travel = travelled_deg(held / np.linalg.norm(held, axis=1, keepdims=True))
        if method == "SLERP":
            assert not said and travel == pytest.approx(911, abs=1)
            continue
        assert abs(travel - 911) > 180, travel
        assert len(said) == 1 and len(said[0]) <= 200, said
        m = re.match(r"SQUAD turns (\d+)° between frames 49 and 97, where the animation turns (\d+)°", said[0])
        assert m and abs(int(m[1]) - travel) < 0.01 * travel and abs(int(m[2]) - 911) < 2, said[0]
