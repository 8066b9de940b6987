"""Live (issue 26): key as usual in your own action, the flight follows (docs/live.md).

Edits are made as Blender's UI makes them (keyframe_insert, Insert Keyframe, keyframe_points),
the handler path runs on ``view_layer.update()``, and the timer's work (``refresh_all``) is called
directly: the bpy module runs no timers.
"""

import bpy
import numpy as np
from mathutils import Quaternion

from addon import core
from addon.blender.animation.actions import object_fcurves
from addon.blender.operations import bake as bake_op, live as live_op
from addon.ui import live_handlers

from flight_scene import curve_snapshot, evaluated_rotations, run

KEYS = {1: Quaternion((1, 0, 0), 0.0), 13: Quaternion((0, 0, 1), 1.2),
        25: Quaternion((1, 0, 0), 0.9) @ Quaternion((0, 0, 1), 1.2), 41: Quaternion((0, 1, 0), -0.7)}


def keyed(name="Cam", keys=KEYS):
    ob = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    bpy.context.scene.collection.objects.link(ob)
    ob.rotation_mode = "QUATERNION"
    for f, q in keys.items():
        ob.rotation_quaternion = q
        ob.keyframe_insert("rotation_quaternion", frame=f)
    return ob


def user_keys(ob):
    """{frame: Quaternion} read from the F-curves of ``ob``'s active action (the user's, while live)."""
    fcs = sorted((fc for fc in object_fcurves(ob) if fc.data_path == "rotation_quaternion"),
                 key=lambda fc: fc.array_index)
    assert len(fcs) == 4
    out = {}
    for i in range(len(fcs[0].keyframe_points)):
        out[fcs[0].keyframe_points[i].co[0]] = Quaternion([fc.keyframe_points[i].co[1] for fc in fcs])
    return out


def assert_flies_squad_through(ob, keys):
    """The depsgraph's rotation is each keyed rotation at its frame (mathutils) and SQUAD between."""
    frames = sorted(keys)
    got = evaluated_rotations(ob, frames)
    for f, q in zip(frames, got):
        assert abs(Quaternion(q).rotation_difference(keys[f]).angle) < 1e-4, f
    quats = core.make_continuous(np.array([tuple(keys[f].normalized()) for f in frames]))
    between = np.arange(frames[0], frames[-1] + 0.5, 1.0)
    want = core.sample(quats, frames, between, "SQUAD")
    got = evaluated_rotations(ob, between)
    assert np.degrees(core.angle_between(got, want)).max() < 0.05


def live_on(ob):
    assert run("live", ob) == {"FINISHED"}
    assert ob.qflight.live and ob.qflight.is_baked


def settle():
    bpy.context.view_layer.update()
    return live_op.refresh_all()


def test_live_on_plays_the_flight_from_the_nla_under_the_users_action(registered):
    ob = keyed()
    live_on(ob)
    s = ob.qflight
    assert ob.animation_data.action == s.original_action != s.flight_action
    assert [t.name for t in ob.animation_data.nla_tracks] == ["Quaternion Flight"]
    assert ob.animation_data.nla_tracks[0].strips[0].action == s.flight_action
    assert all(fc.mute for fc in object_fcurves(ob))
    assert {f: tuple(q) for f, q in user_keys(ob).items()} == \
        {f: tuple(Quaternion(tuple(np.float32(q)))) for f, q in KEYS.items()}
    assert_flies_squad_through(ob, KEYS)
    assert run("live", ob) == {"FINISHED"}                     # off: the flight stays, as after a bake
    assert not s.live and ob.animation_data.action == s.flight_action and not ob.animation_data.nla_tracks
    assert_flies_squad_through(ob, KEYS)


def test_insert_move_delete_a_key_and_the_flight_follows(registered):
    ob = keyed()
    live_on(ob)
    keys = dict(KEYS)
    before = live_handlers.scheduled["count"]
    # 1. key a rotation at a new frame, as the I key does
    bpy.context.scene.frame_set(33)
    ob.rotation_quaternion = keys[33] = Quaternion((1, 1, 0), 0.5)
    assert ob.keyframe_insert("rotation_quaternion", frame=33)
    bpy.context.view_layer.update()
    assert live_handlers.scheduled["count"] == before + 1      # the handler saw it and scheduled a re-bake
    assert len(live_op.refresh_all()) == 1
    assert user_keys(ob).keys() == keys.keys()
    assert_flies_squad_through(ob, keys)
    # 2. move the key at frame 25 to frame 21 (the Dope Sheet's grab)
    for fc in (fc for fc in object_fcurves(ob) if fc.data_path == "rotation_quaternion"):
        kp = fc.keyframe_points[2]
        for attr in ("co", "handle_left", "handle_right"):
            getattr(kp, attr)[0] -= 4.0
        fc.update()
    keys[21] = keys.pop(25)
    assert len(settle()) == 1
    assert_flies_squad_through(ob, keys)
    # 3. delete the key at frame 13
    for fc in (fc for fc in object_fcurves(ob) if fc.data_path == "rotation_quaternion"):
        fc.keyframe_points.remove(fc.keyframe_points[1])
    del keys[13]
    assert len(settle()) == 1
    got = user_keys(ob)
    assert sorted(got) == sorted(keys)
    assert all(abs(got[f].rotation_difference(keys[f]).angle) < 1e-6 for f in keys)   # as the user set them
    assert_flies_squad_through(ob, keys)
    assert ob.qflight.keys[-1].frame == 41 and len(ob.qflight.keys) == 4


def test_insert_keyframe_operator_is_not_refused(registered):
    ob = keyed()
    live_on(ob)
    area = next(a for a in bpy.context.window.screen.areas if a.type == "VIEW_3D")
    bpy.context.scene.frame_set(50)
    ob.rotation_quaternion = q = Quaternion((0, 1, 1), 0.8)
    with bpy.context.temp_override(area=area, space_data=area.spaces.active, object=ob, active_object=ob,
                                   selected_objects=[ob], selected_editable_objects=[ob]):
        assert bpy.ops.anim.keyframe_insert_by_name(type="Rotation") == {"FINISHED"}
    assert abs(user_keys(ob)[50].rotation_difference(q).angle) < 1e-6
    assert len(settle()) == 1
    assert_flies_squad_through(ob, {**KEYS, 50: q})


def test_no_work_when_nothing_changed_and_none_without_live(registered, monkeypatch):
    ob, other = keyed(), keyed("Other")
    live_on(ob)
    untouched = curve_snapshot(object_fcurves(other))
    bakes = []
    real = bake_op.op
    monkeypatch.setattr(bake_op, "op", lambda *a, **k: bakes.append(a) or real(*a, **k))
    before = live_handlers.scheduled["count"]
    for f in (5, 17, 30):
        bpy.context.scene.frame_set(f)
    assert settle() == [] and bakes == [] and live_handlers.scheduled["count"] == before
    other.rotation_quaternion = Quaternion((0, 0, 1), 2.0)
    other.keyframe_insert("rotation_quaternion", frame=60)          # an object without Live: never touched
    assert settle() == [] and bakes == [] and live_handlers.scheduled["count"] == before
    assert not other.qflight.is_baked and not other.animation_data.nla_tracks and not other.qflight.keys
    assert curve_snapshot(object_fcurves(other)).keys() == untouched.keys()
    ob.qflight.method = "SLERP"                                   # a setting the flight depends on
    assert len(settle()) == 1 and len(bakes) == 1
    assert settle() == [] and len(bakes) == 1


def test_a_refused_rebake_keeps_the_last_flight_and_says_so_once(registered):
    ob = keyed()
    live_on(ob)
    flight = curve_snapshot(object_fcurves_of(ob.qflight.flight_action, ob))
    ob.delta_rotation_quaternion = Quaternion((0, 0, 1), 0.3)
    ob.keyframe_insert("delta_rotation_quaternion", frame=1)       # an animated delta: a bake refuses it
    (result,) = settle()
    assert result.refused
    assert [p.severity for p in ob.qflight.last_problems] == ["REFUSAL"]
    assert ob.qflight.last_operation == "Live"
    assert settle() == []                                          # stored once, not retried per update
    assert curve_snapshot(object_fcurves_of(ob.qflight.flight_action, ob)) == flight
    assert [t.name for t in ob.animation_data.nla_tracks] == ["Quaternion Flight"]
    assert ob.animation_data.action == ob.qflight.original_action


def object_fcurves_of(action, ob):
    from addon.blender.animation.actions import action_fcurves
    return action_fcurves(action, ob.qflight.original_slot or None)


def test_restore_while_live_puts_the_users_animation_back(registered):
    ob = keyed()
    user = ob.animation_data.action
    live_on(ob)
    assert run("restore_keys", ob) == {"FINISHED"}
    assert ob.animation_data.action == user and not ob.animation_data.nla_tracks
    assert not ob.qflight.live and not any(fc.mute for fc in object_fcurves(ob))
    assert settle() == []


def test_one_undo_takes_an_edit_and_its_rebake_back(registered):
    ob = keyed()
    live_on(ob)
    bpy.ops.ed.undo_push(message="live on")
    bpy.context.scene.frame_set(33)
    ob.rotation_quaternion = Quaternion((1, 1, 0), 0.5)
    ob.keyframe_insert("rotation_quaternion", frame=33)
    bpy.ops.ed.undo_push(message="Insert Keyframe")            # what the operator pushes, before the timer
    assert len(settle()) == 1
    assert 33 in user_keys(bpy.data.objects["Cam"])
    bpy.ops.ed.undo()
    ob = bpy.data.objects["Cam"]
    assert sorted(user_keys(ob)) == sorted(KEYS)
    assert live_op.pending() == []                             # the flight back with the keys, nothing to redo
    assert_flies_squad_through(ob, KEYS)


def test_the_handler_runs_only_while_the_file_has_a_live_target(tmp_path):
    import addon
    handlers = bpy.app.handlers.depsgraph_update_post
    addon.register()
    try:
        assert live_handlers.on_depsgraph_update not in handlers          # a file without Live: no Python
        ob = keyed()
        live_on(ob)
        assert live_handlers.on_depsgraph_update in handlers
        path = str(tmp_path / "live.blend")
        bpy.ops.wm.save_as_mainfile(filepath=path)
        assert run("live", ob) == {"FINISHED"} and not ob.qflight.live    # off again: gone
        assert live_handlers.on_depsgraph_update not in handlers
        bpy.ops.wm.open_mainfile(filepath=path)                           # a live file opened: back
        assert live_handlers.on_depsgraph_update in handlers
        bpy.ops.wm.read_homefile(use_empty=True)
        assert live_handlers.on_depsgraph_update not in handlers
    finally:
        addon.unregister()
    assert live_handlers.on_depsgraph_update not in handlers and live_handlers.on_load not in bpy.app.handlers.load_post


def test_the_saved_file_plays_the_flight_without_the_add_on(tmp_path):
    import addon
    addon.register()
    try:
        ob = keyed()
        live_on(ob)
        frames = np.arange(1, 42, 2.5)
        flown = evaluated_rotations(ob, frames)
        path = str(tmp_path / "live.blend")
        bpy.ops.wm.save_as_mainfile(filepath=path)
    finally:
        addon.unregister()
    bpy.ops.wm.open_mainfile(filepath=path)
    ob = bpy.data.objects["Cam"]
    assert not hasattr(ob, "qflight")
    assert np.degrees(core.angle_between(evaluated_rotations(ob, frames), flown)).max() < 1e-4
    assert_flies_squad_through(ob, KEYS)


def test_the_handler_waits_while_playing_or_rendering_and_during_a_rebake(registered, monkeypatch):
    ob = keyed()
    live_on(ob)
    before = live_handlers.scheduled["count"]
    ob.rotation_quaternion = Quaternion((1, 1, 0), 0.5)
    ob.keyframe_insert("rotation_quaternion", frame=33)
    monkeypatch.setattr(live_handlers, "_playing_or_rendering", lambda: True)
    bpy.context.view_layer.update()
    assert live_handlers.scheduled["count"] == before
    assert live_handlers.run_refresh() == live_handlers.DELAY_S and live_op.pending()   # the timer waits too
    monkeypatch.setattr(live_handlers, "_playing_or_rendering", lambda: False)
    monkeypatch.setitem(live_op._state, "busy", True)
    ob.rotation_quaternion = Quaternion((1, 1, 0), 0.6)        # an update the re-bake itself would cause
    bpy.context.view_layer.update()
    assert live_handlers.scheduled["count"] == before
    monkeypatch.setitem(live_op._state, "busy", False)
    assert live_handlers.run_refresh() is None and live_op.pending() == []
