"""Faithful to the user's file: one scene per feature of Blender's transform stack.

For each (fidelity_scenes.py): capture, bake, restore and compare run through the
operators; the oracle is the depsgraph's world matrices, read with mathutils (nothing
of the add-on's math). After a bake the world rotation at every key time is within
0.01° and the world location is unchanged (at every frame where location was not
re-pathed), or the bake is refused and nothing changed; after Restore everything is
exactly as before; every comparison twin equals the user's object at every key time,
and renders nothing.
"""

import math

import bpy
import pytest
from mathutils import Matrix, Quaternion

from addon.blender.compare import twins as twin_lib
from fidelity_oracle import (angle_deg, assert_said, delta_rotation, frames_around, location_error, matrix_error,
                             refused,
                             rotation_error_deg, scale_error, state, world)
from fidelity_scenes import CASES, KEYS, SLOTTED, euler_keyed, new_object
from fidelity_scenes_stack import STACK_CASES
from flight_scene import run

ROT_TOL_DEG, LOC_TOL = 0.01, 1e-4


@pytest.mark.parametrize("name", list(CASES) + list(STACK_CASES))
def test_fidelity(registered, name, tmp_path, capfd):
    if name == "slotted_action" and not SLOTTED:
        pytest.skip("slotted actions exist on Blender 4.4 and later")
    case = {**CASES, **STACK_CASES}[name](tmp_path)
    obj = case.obj
    if not case.capture_refuse:                  # the oracle sees the animation (not a stale matrix)
        assert obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).is_evaluated
    times, frames = case.key_times, frames_around(case.key_times)
    at_keys, at_frames = world(obj, times), world(obj, frames)
    others = {o.name: world(o, frames) for o in case.others}
    delta = delta_rotation(obj)
    before = state(obj)

    if case.capture_refuse and not case.add_refused:     # the scene, not the object: poses by hand
        refused(obj, "capture_keys", case.capture_refuse)
        assert len(obj.qflight.keys) == 0
        for f in (1.0, 20.0):
            assert run("add_key", obj, frame=f) == {"FINISHED"}
        for op, who in (("bake", "a bake"), ("compare", "Compare")):
            refused(obj, op, case.capture_refuse.replace("Capture", who))
        assert not twin_lib.twins_of(obj.name)
        return
    if case.capture_refuse:                      # linked data: nothing is written, key poses included
        for op in ("capture_keys", "bake", "compare"):
            refused(obj, op, case.capture_refuse)
        assert len(obj.qflight.keys) == 0
        with pytest.raises(RuntimeError, match="linked"):
            run("add_key", obj)
        assert len(obj.qflight.keys) == 0
        return

    capfd.readouterr()
    sc = bpy.context.scene
    sc.frame_set(7, subframe=0.25)
    assert run("capture_keys", obj) == {"FINISHED"}
    assert (sc.frame_current, sc.frame_subframe) == (7, 0.25)         # the frame is put back
    assert_said(capfd.readouterr().out, case.capture_warn)
    assert [p.frame for p in obj.qflight.keys] == pytest.approx(times, abs=0)
    before = state(obj)                          # capture wrote the key poses, nothing else

    if case.refuse:
        refused(obj, "bake", case.refuse)
        assert world(obj, frames) == at_frames
    else:
        assert run("bake", obj) == {"FINISHED"}
        assert_said(capfd.readouterr().out, case.warn)
        assert obj.qflight.is_baked
        # the delta stays a delta: carried over as the equivalent quaternion delta (docs/flights.md)
        assert obj.rotation_mode == "QUATERNION"
        assert angle_deg(Quaternion(obj.delta_rotation_quaternion), delta) < 1e-4
        assert rotation_error_deg(world(obj, times), at_keys) < ROT_TOL_DEG
        assert location_error(world(obj, times), at_keys) < LOC_TOL
        assert scale_error(world(obj, times), at_keys) < 1e-5
        if not case.sheared:
            assert scale_error(world(obj, frames), at_frames) < 1e-5
        assert matrix_error(world(obj, times), at_keys) < 1e-4     # mirrored and sheared poses too
        if not case.relocated:
            assert location_error(world(obj, frames), at_frames) < 1e-5
        for o in case.others:
            assert world(o, frames) == others[o.name], f"{o.name} moved"
        assert run("restore_keys", obj) == {"FINISHED"}
        assert state(obj) == before
        assert world(obj, frames) == at_frames           # exactly as before

    if case.compare_refuse:
        refused(obj, "compare", case.compare_refuse, euler_order=case.euler_order)
        assert not twin_lib.twins_of(obj.name)
        return
    capfd.readouterr()
    assert run("compare", obj, euler_order=case.euler_order) == {"FINISHED"}
    assert_said(capfd.readouterr().out, case.compare_warn)
    twins = twin_lib.twins_of(obj.name)
    assert list(twins) == ["EULER", "QUATERNION", "SLERP", "SQUAD"]       # the four twins, never none
    for kind, twin in twins.items():
        got = world(twin, times)
        assert rotation_error_deg(got, at_keys) < ROT_TOL_DEG, kind
        assert location_error(got, at_keys) < LOC_TOL, kind
        assert scale_error(got, at_keys) < 1e-5, kind
        assert matrix_error(got, at_keys) < 1e-4, kind
        assert twin.hide_render and twin.data == obj.data
        assert len(twin.constraints) == len(obj.constraints) and twin.parent == obj.parent
    assert state(obj) == before                  # Compare changed nothing of the user's
    assert world(obj, frames) == at_frames
    for o in case.others:
        assert world(o, frames) == others[o.name], f"{o.name} moved"
    assert run("remove_comparison", obj) == {"FINISHED"}
    assert not twin_lib.twins_of(obj.name) and state(obj) == before


def test_key_poses_moved_by_hand_get_their_path_and_restore_puts_the_static_location_back(registered):
    obj = euler_keyed()                          # location static at (1, -2, 3)
    obj.delta_location = (0.0, 0.0, 1.0)
    run("capture_keys", obj)
    before, frames = state(obj), frames_around(KEYS)
    at_frames = world(obj, frames)
    moved = [(5.0, 0.0, 0.0), (0.0, 5.0, 0.0), (0.0, 0.0, 5.0), (5.0, 5.0, 5.0)]
    for pose, loc in zip(obj.qflight.keys, moved):
        pose.location = loc                      # the user asks for a location path
    assert run("bake", obj) == {"FINISHED"}
    assert location_error(world(obj, KEYS), [Matrix.Translation(v) for v in moved]) < LOC_TOL
    assert run("restore_keys", obj) == {"FINISHED"}
    assert state(obj) == before and world(obj, frames) == at_frames
    assert run("bake", obj) == {"FINISHED"}
    for pose in obj.qflight.keys:
        pose.location = (1.0, -2.0, 4.0)         # back where the object stands: no path any more
    assert run("bake", obj) == {"FINISHED"}
    assert location_error(world(obj, frames), at_frames) < 1e-6
    assert run("restore_keys", obj) == {"FINISHED"}
    assert state(obj) == before and world(obj, frames) == at_frames


def test_key_poses_half_a_turn_apart_warn_at_bake(registered, capfd):
    obj = new_object("Obj")
    run("add_key", obj, frame=1.0)
    obj.rotation_euler = (0.0, 0.0, math.pi)
    run("add_key", obj, frame=20.0)
    capfd.readouterr()
    assert run("bake", obj) == {"FINISHED"}
    assert_said(capfd.readouterr().out, ["the key poses at frames 1 and 20 are 180° apart: which way round "
                                         "is ambiguous; add a key pose in between"])


@pytest.mark.parametrize("how", ["object", "collection", "excluded"])
def test_an_object_blender_does_not_evaluate_is_refused_at_capture(registered, how):
    obj = euler_keyed()                          # Blender reads a stale matrix for it: capture must not
    if how == "object":
        obj.hide_viewport = True
    else:
        coll = bpy.data.collections.new("Set")
        bpy.context.scene.collection.children.link(coll)
        coll.objects.link(obj)
        bpy.context.scene.collection.objects.unlink(obj)
        if how == "collection":
            coll.hide_viewport = True
        else:
            bpy.context.view_layer.layer_collection.children["Set"].exclude = True
    refused(obj, "capture_keys", f"Blender does not evaluate 'Obj' (it is disabled in viewports, or its "
                                 "collection is hidden or excluded from the view layer)")
    assert len(obj.qflight.keys) == 0
