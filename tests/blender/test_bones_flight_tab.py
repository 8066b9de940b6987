"""The Flight tab in Pose Mode: the active bone's key poses, bake and comparison, Bake Selected Bones;
a camera riding a bone shows that bone. Recorded with the recording layout (layout_recorder.py)."""

import bpy

from addon.samples.scenes import build_sample
from flight_scene import run
from layout_recorder import draw_panel
from addon.ui.panel import QFLIGHT_PT_flight


def text(tab):
    return " ".join(i.text for i in tab.items if i.kind == "label")


def enabled(tab, idname, index=0):
    return tab.operators()[idname][index].enabled


def test_pose_mode_shows_the_active_bone(registered):
    scene, rig = build_sample("shoulder_swing", bpy.context.scene)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="POSE")
    rig.data.bones.active = rig.data.bones["UpperArm"]
    tab = draw_panel(QFLIGHT_PT_flight, rig)
    assert "Bone 'UpperArm' of 'Rig'" in tab.labels()
    assert "Key Poses (5)" in tab.labels()
    lists = [i for i in tab.items if i.kind == "list"]
    assert len(lists) == 1
    frames = [i.value for i in tab.items if i.kind == "prop" and i.prop == "frame"]
    assert frames == [1.0, 21.0, 41.0, 61.0, 81.0]                         # the bone's own key poses
    assert enabled(tab, "qflight.bake") and not enabled(tab, "qflight.restore_keys")
    bakes = tab.operators()["qflight.bake"]
    assert [b.text for b in bakes] == ["Bake Flight", "Bake Selected Bones"]
    assert bakes[1].props.values == {"selected_bones": True}
    assert enabled(tab, "qflight.compare")
    assert tab.props()["method"].data == rig.pose.bones["UpperArm"].qflight

    rig.data.bones.active = rig.data.bones["Forearm"]                      # another bone: its own (empty) list
    tab = draw_panel(QFLIGHT_PT_flight, rig)
    assert "Bone 'Forearm' of 'Rig'" in tab.labels() and "Key Poses (0)" in tab.labels()
    assert not enabled(tab, "qflight.bake")

    rig.data.bones.active = rig.data.bones["UpperArm"]
    assert run("bake", rig) == {"FINISHED"}                                 # the active bone
    tab = draw_panel(QFLIGHT_PT_flight, rig)
    assert enabled(tab, "qflight.restore_keys")
    assert any(label.startswith("Baked: ") for label in tab.labels())


def test_camera_on_a_bone_shows_that_bone(registered):
    scene, cam = build_sample("camera_crane", bpy.context.scene)
    tab = draw_panel(QFLIGHT_PT_flight, cam)
    assert "'Camera' rides bone 'Arm'" in tab.labels()
    assert "Key Poses (5)" in tab.labels()
    assert "qflight.bake" in tab.operators() and len(tab.operators()["qflight.bake"]) == 1
