"""The Flight tab's Problems box: the last operation's refusal or warnings on the target, each with a
button that selects what it names (qflight.select_named), drawn from cached state only.

Oracles: the sentences are the operators' own reports (``bpy.ops`` raises the ERROR one); what is
named is what the test added (a constraint, a driver, a bone); what selecting does is Blender's
own selection state (``fcurve.select``, ``constraint.active``, the bone's selection and
``bones.active``, ``view_layer.objects.active``).
"""

import bpy
import pytest

from addon.blender.animation import actions
from addon.blender.animation.bone_target import BoneTarget, bone_selected
from addon.blender.animation.target import Target
from addon.blender.operations.result import store_problems
from addon.problems import REFUSAL, WARNING, refusal, warning
from addon.ui import panel_state
from addon.ui.panel import QFLIGHT_PT_flight
from bone_rig import key_bone, rig
from flight_scene import keyed_camera, run
from layout_recorder import draw_panel

pytestmark = pytest.mark.usefixtures("registered")


def stored(owner):
    return [(p.severity, p.sentence, p.names.split("\n") if p.names else []) for p in owner.qflight.last_problems]


def box_of(tab):
    """The Problems box: its heading, its sentences (wrapped lines joined) and the names its buttons select."""
    head = next((i for i in tab.items if i.kind == "label" and i.text.startswith("Last ")), None)
    if head is None:
        return None
    box = head.layout
    inside = [i for i in tab.items if box in list(i.layout.chain())]
    said = " ".join(i.text for i in inside if i.kind == "label" and i is not head)
    names = [i.props.values["name"] for i in inside if i.kind == "operator" and i.idname == "qflight.select_named"]
    alert = " ".join(i.text for i in inside if i.kind == "label" and i.alert)
    return head.text, said, names, alert


def test_bake_warnings_shown_with_what_they_name_and_selected(registered):
    cam = keyed_camera(mode="XYZ")
    assert run("capture_keys", cam) == {"FINISHED"}
    assert box_of(draw_panel(QFLIGHT_PT_flight, cam))[0] == "Last Capture Key Poses"
    track = cam.constraints.new("TRACK_TO")
    other = cam.constraints.new("LIMIT_LOCATION")
    driver = cam.driver_add("rotation_euler", 2)
    assert run("bake", cam) == {"FINISHED"}
    got = stored(cam)
    assert (WARNING, f"constraints override the baked rotation: {track.name}", [track.name]) in got
    assert any(sev == WARNING and names == ["rotation_euler[2]"] and "driver" in text for sev, text, names in got)
    tab = draw_panel(QFLIGHT_PT_flight, cam)
    head, said, names, alert = box_of(tab)
    assert head == "Last Bake Flight" and not alert                    # warnings: no alert
    for _, text, _ in got:
        assert text in said
    assert track.name in names and "rotation_euler[2]" in names
    # the constraint's button makes it the active constraint
    other.active = True
    assert run("select_named", cam, name=track.name) == {"FINISHED"}
    assert track.active and not other.active
    # the channel's button selects the driver's F-curve and no other curve of the object
    keyed = list(actions.object_fcurves(cam))
    for fc in keyed + list(cam.animation_data.drivers):
        fc.select = True
    cam.driver_add("rotation_euler", 0).select = True
    assert run("select_named", cam, name="rotation_euler[2]") == {"FINISHED"}
    assert driver.select and keyed
    assert not any(fc.select for fc in keyed)
    assert [fc.array_index for fc in cam.animation_data.drivers if fc.select] == [2]


def test_refusal_shown_alert_then_replaced_by_the_next_operation(registered):
    cam = keyed_camera(mode="XYZ")
    assert run("capture_keys", cam) == {"FINISHED"}
    cam.driver_add("delta_rotation_euler", 0)
    with pytest.raises(RuntimeError) as exc:
        run("bake", cam)
    said_by_op = str(exc.value).strip().removeprefix("Error: ")
    ((sev, text, names),) = stored(cam)
    assert sev == REFUSAL and said_by_op.startswith(text) and names == ["delta_rotation_euler[0]"]
    head, said, buttons, alert = box_of(draw_panel(QFLIGHT_PT_flight, cam))
    assert head == "Last Bake Flight" and said == alert and text in alert
    assert buttons == ["delta_rotation_euler[0]"]
    # the next operation's problems replace them: its warnings only, no alert
    cam.animation_data.drivers.remove(cam.animation_data.drivers[0])
    assert run("bake", cam) == {"FINISHED"}
    assert stored(cam) and all(sev == WARNING for sev, _, _ in stored(cam))
    head, said, buttons, alert = box_of(draw_panel(QFLIGHT_PT_flight, cam))
    assert head == "Last Bake Flight" and text not in said and not alert and not buttons
    # none: no box
    store_problems([Target(cam)], [], "Bake Flight")
    assert box_of(draw_panel(QFLIGHT_PT_flight, cam)) is None


def test_drawn_from_cached_state(registered, monkeypatch):
    cam = keyed_camera(mode="XYZ")
    cam.constraints.new("TRACK_TO")
    assert run("capture_keys", cam) == {"FINISHED"}
    assert run("bake", cam) == {"FINISHED"}
    calls = []
    real = panel_state.named
    monkeypatch.setattr(panel_state, "named", lambda *a: calls.append(1) or real(*a))
    for _ in range(4):
        draw_panel(QFLIGHT_PT_flight, cam)
    named = sum(len(p.names.split("\n")) for p in cam.qflight.last_problems if p.names)
    assert named and len(calls) == named                      # each name looked up once, not per redraw


def test_select_named_bone_in_pose_mode(registered):
    arm = rig()                                               # in Pose Mode
    arm.data.bones.active = arm.data.bones["Upper"]
    for pb in arm.pose.bones:
        (pb if hasattr(pb, "select") else pb.bone).select = pb.name == "Upper"
    assert run("select_named", arm, name="Lower") == {"FINISHED"}
    assert arm.data.bones.active.name == "Lower"
    assert [pb.name for pb in arm.pose.bones if bone_selected(pb)] == ["Lower"]
    assert run("select_named", arm, name="Rig:Other") == {"FINISHED"}    # as a bone target names itself
    assert arm.data.bones.active.name == "Other"
    assert [pb.name for pb in arm.pose.bones if bone_selected(pb)] == ["Other"]


def test_select_named_bone_channel_and_object(registered):
    arm = rig()
    key_bone(arm, "Upper")
    key_bone(arm, "Lower")
    arm.data.bones.active = arm.data.bones["Upper"]
    curves = list(actions.object_fcurves(arm))
    for fc in curves:
        fc.select = True
    assert run("select_named", arm, name="rotation_quaternion[1]") == {"FINISHED"}
    upper = BoneTarget(arm, "Upper")
    chosen = [fc for fc in curves if fc.select]
    assert [(fc.data_path, fc.array_index) for fc in chosen] == [(upper.path("rotation_quaternion"), 1)]
    # an object: selected and made active, but not from another object's Pose Mode
    cam = bpy.data.objects.new("Other Cam", None)
    bpy.context.scene.collection.objects.link(cam)
    with pytest.raises(RuntimeError):
        run("select_named", arm, name="Other Cam")
    assert bpy.context.view_layer.objects.active == arm
    bpy.ops.object.mode_set(mode="OBJECT")
    assert run("select_named", arm, name="Other Cam") == {"FINISHED"}
    assert bpy.context.view_layer.objects.active == cam and cam.select_get() and not arm.select_get()
    assert run("select_named", cam, name="no such thing") == {"CANCELLED"}


def test_several_targets_keep_their_own_problems(registered):
    arm = rig()
    a, b = BoneTarget(arm, "Upper"), BoneTarget(arm, "Lower")
    store_problems([a, b], [warning("'Rig:Upper': one", "rotation_euler[0]"), warning("'Rig:Lower': two"),
                            refusal("shared")], "Bake Flight")
    assert [p.sentence for p in a.settings.last_problems] == ["'Rig:Upper': one", "shared"]
    assert [p.sentence for p in b.settings.last_problems] == ["'Rig:Lower': two", "shared"]
    assert a.settings.last_problems[0].names == "rotation_euler[0]" and a.settings.last_operation == "Bake Flight"


def test_bone_bake_warning_names_the_bone_constraint(registered):
    arm = rig()                                               # in Pose Mode
    key_bone(arm, "Upper")
    arm.data.bones.active = arm.data.bones["Upper"]
    aim = arm.pose.bones["Upper"].constraints.new("TRACK_TO")
    aim.name = "Aim"
    keep = arm.pose.bones["Upper"].constraints.new("LIMIT_SCALE")
    assert run("capture_keys", arm) == {"FINISHED"}
    assert run("bake", arm) == {"FINISHED"}
    assert any("Aim" in names for _, _, names in stored(arm.pose.bones["Upper"]))
    assert not arm.qflight.last_problems                      # kept on the bone, not on the armature
    head, said, names, alert = box_of(draw_panel(QFLIGHT_PT_flight, arm))
    assert head == "Last Bake Flight" and "Aim" in names
    keep.active = True
    assert run("select_named", arm, name="Aim") == {"FINISHED"}
    assert aim.active and not keep.active
