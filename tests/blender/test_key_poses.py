"""Key poses: capture in every rotation mode, add from object / 3D view / aimed, edit, jump."""

import bpy
import numpy as np
import pytest
from mathutils import Matrix, Vector

from addon import core
from addon.samples.flights import gimbal_dive
from flight_scene import keyed_camera, run

MODES = list(core.ORDERS) + ["QUATERNION", "AXIS_ANGLE"]


def poses(obj):
    k = obj.qflight.keys
    return (np.array([p.frame for p in k]), np.array([tuple(p.location) for p in k]),
            np.array([tuple(p.rotation) for p in k]))


@pytest.mark.parametrize("mode", MODES)
def test_capture_in_every_rotation_mode(registered, mode):
    flight = gimbal_dive()
    cam = keyed_camera(mode=mode)
    assert run("capture_keys", cam) == {"FINISHED"}
    frames, locs, quats = poses(cam)
    assert np.array_equal(frames, flight.frames)
    assert np.allclose(locs, flight.locations, atol=1e-5)
    assert np.all(core.angle_between(quats, flight.quaternions) < 1e-5)


def test_capture_takes_location_only_frames_and_reads_the_original_after_a_bake(registered):
    cam = keyed_camera()
    cam.location = (5, 5, 5)
    cam.keyframe_insert("location", frame=60)
    run("capture_keys", cam)
    assert 60 in poses(cam)[0]
    run("bake", cam)
    run("capture_keys", cam)                 # reads the user's action, not the bake
    assert len(cam.qflight.keys) == 6 and cam.rotation_mode == "QUATERNION"


def test_add_key_from_the_object_at_the_current_frame(registered):
    cam = bpy.data.objects.new("Cam", None)
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "ZXY"
    cam.rotation_euler = (0.3, -0.2, 1.1)
    cam.location = (1, 2, 3)
    bpy.context.scene.frame_set(12)
    assert run("add_key", cam) == {"FINISHED"}
    frames, locs, quats = poses(cam)
    assert frames.tolist() == [12] and np.allclose(locs, [[1, 2, 3]])
    assert core.angle_between(quats[0], core.from_euler([0.3, -0.2, 1.1], "ZXY")) < 1e-6
    run("add_key", cam, frame=5)
    run("add_key", cam, frame=30)
    assert poses(cam)[0].tolist() == [5, 12, 30]                  # kept in frame order
    cam.location = (9, 9, 9)
    run("add_key", cam, frame=12)                                 # same frame: replaced
    assert len(cam.qflight.keys) == 3 and tuple(cam.qflight.keys[1].location) == (9, 9, 9)


def test_add_key_from_the_3d_view(registered):
    cam = bpy.data.objects.new("Cam", None)
    bpy.context.scene.collection.objects.link(cam)
    area = next(a for a in bpy.context.window.screen.areas if a.type == "VIEW_3D")
    r3d = area.spaces.active.region_3d
    turn = Matrix.Rotation(0.7, 3, "Z") @ Matrix.Rotation(1.2, 3, "X")
    r3d.view_rotation = turn.to_quaternion()            # what flying the view changes
    r3d.view_location = (1, 1, 1)
    r3d.view_distance = 5.0
    eye = Vector((1, 1, 1)) + turn @ Vector((0, 0, 5))
    with bpy.context.temp_override(area=area, space_data=area.spaces.active, active_object=cam, object=cam):
        assert bpy.ops.qflight.add_key("EXEC_DEFAULT", source="VIEW", frame=3) == {"FINISHED"}
    _, locs, quats = poses(cam)
    assert np.allclose(locs[0], tuple(eye), atol=1e-4)
    assert core.angle_between(quats[0], tuple(turn.to_quaternion())) < 1e-4


def test_add_key_aimed_at_a_target_with_a_level_horizon(registered):
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    target = bpy.data.objects.new("Target", None)
    for o in (cam, target):
        bpy.context.scene.collection.objects.link(o)
    cam.location = (0, -10, 4)
    target.location = (3, 2, 0)
    cam.qflight.aim_target = target
    assert run("add_key", cam, aim=True, frame=1) == {"FINISHED"}
    q = tuple(cam.qflight.keys[0].rotation)
    forward = core.rotate(q, [0, 0, -1])
    assert np.allclose(forward, (np.array([3, 2, 0]) - [0, -10, 4]) / np.linalg.norm([3, 12, -4]), atol=1e-6)
    assert abs(core.rotate(q, [1, 0, 0])[2]) < 1e-6                  # local X level: no roll
    assert core.rotate(q, [0, 1, 0])[2] > 0                           # up is up
    mu = (Vector((3, 2, 0)) - Vector((0, -10, 4))).to_track_quat("-Z", "Y")
    assert core.angle_between(q, tuple(mu)) < 1e-5                    # as Blender's own track quat


def test_add_key_aim_needs_a_target(registered):
    cam = bpy.data.objects.new("Cam", None)
    bpy.context.scene.collection.objects.link(cam)
    with pytest.raises(RuntimeError, match="set an Aim At object"):
        run("add_key", cam, aim=True)
    assert len(cam.qflight.keys) == 0


def test_remove_and_jump(registered):
    cam = keyed_camera()
    run("capture_keys", cam)
    bpy.context.scene.frame_set(7)
    assert run("jump_to_key", cam, index=2) == {"FINISHED"}
    assert bpy.context.scene.frame_current == 49
    assert run("remove_key", cam, index=2) == {"FINISHED"}
    assert poses(cam)[0].tolist() == [1, 25, 73, 97]
    with pytest.raises(RuntimeError, match=r"Index 8 is out of range; accepted: -1 \(the active key pose\) or whole numbers from 0 to 3"):
        run("remove_key", cam, index=8)


def test_key_pose_edits_undo(registered):
    cam = keyed_camera()
    bpy.ops.ed.undo_push(message="keyed")
    run("capture_keys", cam)
    bpy.ops.ed.undo_push(message="captured")
    run("remove_key", cam, index=0)
    bpy.ops.ed.undo_push(message="removed")
    bpy.ops.ed.undo()
    assert len(bpy.data.objects["Cam"].qflight.keys) == 5
    bpy.ops.ed.undo()
    assert len(bpy.data.objects["Cam"].qflight.keys) == 0
    bpy.ops.ed.redo()
    bpy.ops.ed.redo()
    assert len(bpy.data.objects["Cam"].qflight.keys) == 4


def test_a_scale_of_zero_at_a_key_is_refused_in_one_line_naming_the_frame(registered):
    """A flattened object has no rotation to read at that key: one line naming the frame, no poses."""
    obj = bpy.data.objects.new("Flat", None)
    bpy.context.scene.collection.objects.link(obj)
    for f, z, s in ((1, 0.0, 1.0), (10, 1.0, 0.0), (20, 2.0, 1.0)):
        obj.rotation_euler, obj.scale = (0.0, 0.0, z), (s, s, s)
        obj.keyframe_insert("rotation_euler", frame=f)
        obj.keyframe_insert("scale", frame=f)
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj]):
        with pytest.raises(RuntimeError) as err:
            bpy.ops.qflight.capture_keys("EXEC_DEFAULT")
    line = str(err.value).strip().splitlines()[0]
    assert line == ("Error: the scale of 'Flat' is 0 at frame 10, so its rotation there cannot be read: key a "
                    "scale that is not 0 (e.g. 0.001) at that key first")
    assert len(obj.qflight.keys) == 0
