"""Comparison twins never change the user's render or file: hidden, removable, undoable."""


import bpy
from mathutils import Quaternion

from addon.blender.animation import actions
from addon.blender.compare import twins as twin_lib
from addon.blender.animation import twin_marks
from flight_scene import run
from fidelity_oracle import angle_deg, refused, world
from fidelity_scenes import euler_keyed, linked_object


def compared(obj, **kw):
    run("capture_keys", obj)
    assert run("compare", obj, **kw) == {"FINISHED"}
    return twin_lib.twins_of(obj.name)


def test_only_the_rendered_twin_renders(registered):
    obj = euler_keyed(kind="MESH")
    twins = compared(obj)
    assert all(t.hide_render for t in twins.values()) and not obj.hide_render
    with twin_marks.render_only(twins["SQUAD"]):
        assert [k for k, t in twins.items() if not t.hide_render] == ["SQUAD"]
    assert all(t.hide_render for t in twins.values())


def test_restore_removes_the_twins(registered):
    obj = euler_keyed()
    compared(obj)
    assert run("bake", obj) == {"FINISHED"}
    assert run("restore_keys", obj) == {"FINISHED"}
    assert twin_lib.twins_of(obj.name) == {}
    assert bpy.data.collections.get(twin_marks.COLLECTION) is None
    assert not [a for a in bpy.data.actions if a.get("qflight_twin_action")]


def test_remove_comparison_keeps_other_objects_twins_and_is_undoable(registered):
    a, b = euler_keyed("A"), euler_keyed("B", kind="LIGHT")
    compared(a)
    compared(b)
    bpy.ops.ed.undo_push(message="compared")
    with bpy.context.temp_override(active_object=a, object=a):
        assert bpy.ops.qflight.remove_comparison("EXEC_DEFAULT", only_active=True) == {"FINISHED"}
    assert twin_lib.twins_of("A") == {} and len(twin_lib.twins_of("B")) == 4
    bpy.ops.ed.undo_push(message="removed")
    bpy.ops.ed.undo()
    assert len(twin_lib.twins_of("A")) == 4
    assert run("remove_comparison", bpy.data.objects["B"]) == {"FINISHED"}
    assert not twin_marks.twins_in() and "A" in bpy.data.objects and "B" in bpy.data.objects


def test_compare_a_baked_object_copies_its_original(registered):
    # Twins of a baked object are copies of the user's original (Euler delta and mode).
    obj = euler_keyed(mode="ZYX")
    obj.delta_rotation_euler = (0.3, -0.2, 0.5)
    times = [1.0, 12.0, 25.0, 40.0]
    before = world(obj, times)
    before_q = [m.to_quaternion() for m in before]
    run("capture_keys", obj)
    pose = obj.qflight.keys[1]
    pose.rotation = (0.0, 1.0, 0.0, 0.0)          # an edited pose: the bake differs at frame 12
    assert run("bake", obj) == {"FINISHED"}
    twins = compared(obj, euler_order="ZYX")      # capture reads the original, not the bake
    poses = [Quaternion(tuple(p.rotation)) for p in obj.qflight.keys]
    assert max(angle_deg(p, b) for p, b in zip(poses, before_q)) < 1e-3
    for kind, twin in twins.items():
        got = world(twin, times)
        assert max(angle_deg(x.to_quaternion(), y.to_quaternion()) for x, y in zip(got, before)) < 0.01, kind
    assert obj.qflight.is_baked and obj.rotation_mode == "QUATERNION"


def test_library_override_is_refused(registered, tmp_path):
    linked = linked_object(tmp_path)
    override = linked.override_create(remap_local_usages=True)
    assert override.override_library is not None
    for op in ("capture_keys", "bake", "compare"):
        refused(override, op, "'Lib' is a library override and cannot be edited: make it local first")
    assert len(override.qflight.keys) == 0


def test_slerp_and_squad_twins_key_every_sample_whatever_the_bake_default(registered):
    # The bake's default is sparse (Tolerance above 0); Compare's twins stay dense at the
    # measuring resolution, so the figures are measured on their exact curves.
    obj = euler_keyed()
    assert obj.qflight.tolerance_deg > 0
    twins = compared(obj, subframes=2)
    frames = [k.frame for k in obj.qflight.keys]
    want = [frames[0] + i / 2 for i in range(int(round((frames[-1] - frames[0]) * 2)) + 1)]
    for kind in ("SLERP", "SQUAD"):
        curves = [fc for fc in actions.object_fcurves(twins[kind]) if fc.data_path == "rotation_quaternion"]
        assert len(curves) == 4
        for fc in curves:
            assert [kp.co[0] for kp in fc.keyframe_points] == want
