"""The Flight tab as a user meets it: what it draws in each state, from cached state only."""

import json

import bpy
import numpy as np
import pytest

from addon.blender.animation import actions
from addon.ui import panel_state
from addon.ui.panel import QFLIGHT_PT_flight
from addon.samples.flights import gimbal_dive
from addon.samples.scenes import build_sample
from flight_scene import keyed_camera, run
from layout_recorder import draw_panel

FLIGHT_OPS = ("qflight.bake", "qflight.compare", "qflight.capture_keys", "qflight.measure")


def draw(obj):
    return draw_panel(QFLIGHT_PT_flight, obj)


def text(items):
    """What the user reads in ``items`` (labels), wrapped lines joined again."""
    return " ".join(i.text for i in items if i.kind == "label")


def enabled(tab, idname):
    (item, *rest) = tab.operators()[idname]
    return item.enabled


def camera(name="Cam"):
    cam = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    bpy.context.scene.collection.objects.link(cam)
    return cam


def test_nothing_selected(registered):
    tab = draw(None)
    assert tab.labels() == ["Select the camera (or object) to fly"]
    assert not tab.operators() and not tab.props()


def test_camera_without_keys(registered):
    tab = draw(camera())
    labels = tab.labels()
    assert "Key Poses (0)" in labels and "No key poses yet" in labels
    assert not enabled(tab, "qflight.bake") and not enabled(tab, "qflight.restore_keys")
    assert not enabled(tab, "qflight.remove_key") and not enabled(tab, "qflight.render_comparison")
    assert not enabled(tab, "qflight.compare") and "Compare needs two or more key poses" in labels
    assert enabled(tab, "qflight.capture_keys") and enabled(tab, "qflight.add_key")
    assert [i for i in tab.items if i.alert] == []
    # the settings a bake uses, under their names; Tolerance says it is in degrees
    props = tab.props()
    assert {"method", "timing", "subframes", "tolerance_deg", "location_interpolation"} <= set(props)
    assert "°" in props["tolerance_deg"].text
    assert "ease_in" not in props                                           # only when it applies
    # the default Tolerance is above 0 (a sparse bake), so its Location Tolerance is shown
    assert props["tolerance_deg"].value == pytest.approx(0.01) and "location_tolerance" in props


def test_key_poses_listed_with_frames_and_locations(registered):
    cam = keyed_camera(mode="QUATERNION")
    assert run("capture_keys", cam) == {"FINISHED"}
    # the oracle: the frames the camera was keyed at (the gimbal dive's definition)
    frames = [float(f) for f in gimbal_dive().frames]
    tab = draw(cam)
    assert f"Key Poses ({len(frames)})" in tab.labels()
    rows = [i for i in tab.items if any(lay.kind == "list_item" for lay in i.layout.chain())]
    shown_frames = [i.value for i in rows if i.kind == "prop"]
    assert shown_frames == pytest.approx(frames)
    shown_locations = [i for i in rows if i.kind == "label"]
    assert len(shown_locations) == len(frames) > 1
    for i, f in zip(shown_locations, frames):
        bpy.context.scene.frame_set(int(f))
        assert i.text == "({:.2f}, {:.2f}, {:.2f})".format(*cam.matrix_world.translation)
    assert enabled(tab, "qflight.bake") and not enabled(tab, "qflight.restore_keys")
    assert enabled(tab, "qflight.compare") and not enabled(tab, "qflight.render_comparison")
    assert "Compare to see Blender's interpolation beside SLERP and SQUAD" in text(tab.items)
    assert "No key poses yet" not in tab.labels()
    assert tab.operators()["qflight.add_key"][1].props.values == {"source": "VIEW"}
    # Constant Speed shows its ease settings; a tolerance shows the location tolerance
    cam.qflight.timing, cam.qflight.tolerance_deg = "CONSTANT_SPEED", 0.5
    props = draw(cam).props()
    assert {"ease_in", "ease_out", "location_tolerance"} <= set(props)
    # ... and Tolerance 0 (a key every sample) has no location tolerance to show
    cam.qflight.tolerance_deg = 0.0
    assert "location_tolerance" not in draw(cam).props()


def test_baked_shows_the_keys_written_and_restore(registered):
    cam = keyed_camera(mode="XYZ")
    assert run("capture_keys", cam) == {"FINISHED"}
    cam.qflight.tolerance_deg = 0.01
    assert run("bake", cam) == {"FINISHED"}
    w = next(fc for fc in actions.object_fcurves(cam) if fc.data_path == "rotation_quaternion")
    tab = draw(cam)
    box = next(t for t in tab.labels() if t.startswith("Baked:"))
    assert box.startswith(f"Baked: {len(w.keyframe_points)} keys for ")
    assert enabled(tab, "qflight.restore_keys")
    assert run("restore_keys", cam) == {"FINISHED"}
    tab = draw(cam)
    assert not any(t.startswith("Baked:") for t in tab.labels())
    assert not enabled(tab, "qflight.restore_keys")


def test_compared_table_and_verdicts_parsed_once(registered, monkeypatch):
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    assert run("compare", cam) == {"FINISHED"}
    doc = json.loads(cam.qflight.comparison)
    calls = []
    real = panel_state.json.loads
    monkeypatch.setattr(panel_state.json, "loads", lambda s: calls.append(1) or real(s))   # json itself
    tab = draw(cam)
    for _ in range(3):
        draw(cam)
    assert len(calls) <= 1                               # not parsed per redraw
    labels = tab.labels()
    assert list(doc["twins"]) == ["EULER", "QUATERNION", "SLERP", "SQUAD"]
    for kind, m in doc["twins"].items():
        name = kind if kind in ("SLERP", "SQUAD") else kind.title()
        i = labels.index(name)
        assert labels[i + 1] == f"{m['peak_speed_deg_per_frame']:.2f}"
        assert labels[i + 2] == f"{m['max_key_velocity_jump_deg_per_frame']:.2f}"
        assert labels[i + 3] == (str(m["gimbal_frame_count"]) if kind == "EULER" else "–")
        assert m["verdict"] in text(tab.items)
    assert enabled(tab, "qflight.render_comparison") and enabled(tab, "qflight.export_metrics")
    (remove,) = tab.operators()["qflight.remove_comparison"]
    assert remove.enabled and remove.props.values == {"only_active": True}
    # a new comparison is shown at once
    assert run("compare", cam, euler_order="ZYX") == {"FINISHED"}
    new = json.loads(cam.qflight.comparison)
    calls.clear()
    tab = draw(cam)
    assert len(calls) == 1 and new["twins"]["EULER"]["verdict"] in text(tab.items)


def test_unreadable_comparison_says_so(registered):
    cam = camera()
    cam.qflight.comparison = "{not json"
    tab = draw(cam)
    problem = text(i for i in tab.items if i.alert)
    assert problem.startswith("The stored comparison cannot be read") and problem.endswith("run Compare again")


def middle_angles(cam):
    fc = next(fc for fc in actions.object_fcurves(cam) if fc.data_path == "rotation_euler" and fc.array_index == 1)
    return np.degrees([kp.co[1] for kp in fc.keyframe_points])


def test_gimbal_warning_read_once_and_follows_the_keys(registered, monkeypatch):
    cam = keyed_camera(mode="XYZ")                      # the gimbal dive: Y reaches 90°
    assert run("capture_keys", cam) == {"FINISHED"}
    assert np.min(np.abs(np.abs(middle_angles(cam)) - 90)) <= 5          # the oracle: the keys
    calls = []
    real = panel_state.near_gimbal_lock
    monkeypatch.setattr(panel_state, "near_gimbal_lock", lambda o: calls.append(1) or real(o))
    tab = draw(cam)
    for _ in range(3):
        draw(cam)
    assert len(calls) == 1                              # F-curves read once, not per redraw
    alerts = text(i for i in tab.items if i.alert)
    assert alerts == "Euler XYZ: the Y angle reaches gimbal lock (±90°) Compare shows what it does to the camera"
    # re-key clear of the lock and capture again: the warning goes
    for fc in actions.object_fcurves(cam):
        if fc.data_path == "rotation_euler" and fc.array_index == 1:
            for kp in fc.keyframe_points:
                kp.co[1] = kp.handle_left[1] = kp.handle_right[1] = np.radians(20.0)
    assert np.all(np.abs(middle_angles(cam)) < 30)
    assert run("capture_keys", cam) == {"FINISHED"}
    assert not [i for i in draw(cam).items if i.alert]


def test_linked_object_is_refused_with_the_reason(registered, tmp_path):
    lib = str(tmp_path / "props.blend")
    cam = camera("LinkedCam")
    bpy.data.libraries.write(lib, {cam})
    bpy.data.objects.remove(cam)
    with bpy.data.libraries.load(lib, link=True) as (src, dst):
        dst.objects = ["LinkedCam"]
    linked = dst.objects[0]
    bpy.context.scene.collection.objects.link(linked)
    assert linked.library is not None
    tab = draw(linked)
    assert tab.labels() == ["'LinkedCam' is linked from props.blend", "Make it local to fly it"]
    assert not tab.operators() and not tab.props()
    # a library override cannot be baked either (the bake refuses it): said the same way
    override = linked.override_create()
    assert override.override_library is not None and override.library is None
    tab = draw(override)
    assert tab.labels() == ["'LinkedCam' is a library override", "Make it local to fly it"]
    assert not tab.operators()


def test_armature_in_object_mode_points_to_pose_mode(registered):
    rig = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    bpy.context.scene.collection.objects.link(rig)
    tab = draw(rig)
    assert text(tab.items) == "'Rig' is an armature Enter Pose Mode and click a bone to fly it (its key " \
                              "poses, bake, compare)"
    assert not tab.operators() and not tab.props()


def test_comparison_twin_points_to_its_source(registered):
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    assert run("compare", cam) == {"FINISHED"}
    twin = next(o for o in bpy.data.objects if o.get("qflight_twin_of") == cam.name)
    tab = draw(twin)
    assert tab.labels() == [f"A comparison twin of '{cam.name}'", f"Select '{cam.name}' to edit its flight"]
    assert not tab.operators()


@pytest.mark.parametrize("kind", ["MESH", "EMPTY"])
def test_non_camera_object_flies_with_a_note(registered, kind):
    data = bpy.data.meshes.new("Box") if kind == "MESH" else None
    obj = bpy.data.objects.new("Box", data)
    bpy.context.scene.collection.objects.link(obj)
    tab = draw(obj)
    article = "an" if kind == "EMPTY" else "a"
    assert tab.labels()[:2] == [f"'Box' is {article} {kind.lower()}, not a camera",
                                "Its rotation bakes and compares as a camera's would"]
    assert set(FLIGHT_OPS) <= set(tab.operators())


def test_every_setting_and_operator_has_a_description(registered):
    from addon.ui.registration import classes
    missing = []
    for cls in classes:
        if not (cls.__doc__ or "").strip():
            missing.append(cls.__name__)
        if issubclass(cls, bpy.types.Operator):
            module, name = cls.bl_idname.split(".")
            rna = getattr(getattr(bpy.ops, module), name).get_rna_type()
            assert rna.description.strip() or cls.__name__ in missing
        else:
            rna = cls.bl_rna
        own = getattr(cls, "__annotations__", {})
        for p in rna.properties:
            if p.identifier not in own or p.is_hidden:
                continue
            if not p.description.strip():
                missing.append(f"{cls.__name__}.{p.identifier}")
            if p.type == "FLOAT" and p.identifier.endswith("_deg") and "°" not in p.name:
                missing.append(f"{cls.__name__}.{p.identifier} (an angle in degrees must say °)")
            if p.type == "FLOAT" and getattr(p, "array_length", 0) == 4 and "quaternion" in p.identifier \
                    and p.subtype != "QUATERNION":
                missing.append(f"{cls.__name__}.{p.identifier} (a quaternion has subtype QUATERNION)")
            if p.type == "FLOAT" and p.subtype == "ANGLE" and p.identifier.endswith("_deg"):
                missing.append(f"{cls.__name__}.{p.identifier} (ANGLE is radians, the name says degrees)")
    assert not missing, "\n".join(missing)


def test_transform_stack_refusal_and_warnings(registered):
    cam = keyed_camera(mode="XYZ")
    assert run("capture_keys", cam) == {"FINISHED"}
    assert "constraints override" not in text(draw(cam).items)          # drawn once before: cached
    c = cam.constraints.new("TRACK_TO")
    tab = draw(cam)
    info = [i for i in tab.items if i.layout.kind == "box" and i.icon == "INFO"]
    assert "constraints override the baked rotation: " + c.name in text(tab.items) and info
    assert enabled(tab, "qflight.bake") and enabled(tab, "qflight.compare")
    # a driver on the Euler delta: the bake and Compare refuse, and the tab says why first
    cam.driver_add("delta_rotation_euler", 0)
    with pytest.raises(RuntimeError) as refused:
        run("bake", cam)
    said = str(refused.value).strip().removeprefix("Error: ")
    assert "driver" in said
    tab = draw(cam)
    assert text(i for i in tab.items if i.alert).startswith(said)     # the operator's own sentence
    assert not enabled(tab, "qflight.bake") and not enabled(tab, "qflight.compare")
    cam.animation_data.drivers.remove(cam.animation_data.drivers[0])
    assert enabled(draw(cam), "qflight.bake")
