"""One channel for refusals: a refusal raised in stack/, animation/, compare/ and output/ is a
:class:`~addon.problems.Refused` whose Problem names what it is about.

Oracle: the names are the things the test itself keyed or named (a channel, a bone, an object, a
frame, a setting); the sentence is the one the library always said (``str()`` of the exception).
"""

import bpy
import numpy as np
import pytest

from addon.blender.animation import curves, depsgraph
from addon.blender.animation.bone_target import BoneTarget
from addon.blender.animation.target import Target
from addon.blender.compare.build import build_twins
from addon.blender.compare.flight_speed import measure_flight
from addon.blender.output.clip import ClipRequest
from addon.blender.stack.flips import fix_flips
from addon.operation_options import CompareOptions
from addon.problems import REFUSAL, Refused
from bone_rig import rig
from flight_scene import keyed_camera

pytestmark = pytest.mark.usefixtures("registered")


def refused(call, *args):
    with pytest.raises(Refused) as exc:
        call(*args)
    (problem,) = exc.value.problems
    assert problem.severity == REFUSAL and str(exc.value) == problem.sentence
    return problem


# -- the library's refusals name what they are about -------------------------------------------

def test_stack_flips_refusal_names_the_keyed_channels():
    cam = bpy.data.objects.new("Cam", None)
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "QUATERNION"
    for i in (0, 1, 3):                                         # W, X and Z keyed; Y is not
        cam.keyframe_insert("rotation_quaternion", index=i, frame=1)
    p = refused(fix_flips, Target(cam))
    assert "without Y" in p.sentence
    assert p.names == ("rotation_quaternion[0]", "rotation_quaternion[1]", "rotation_quaternion[3]")


def test_animation_refusals_name_the_bone_the_frame_and_the_channel():
    arm = rig()
    assert refused(BoneTarget, arm, "Shin").names == ("Shin",)
    cam = bpy.data.objects.new("Flat", None)
    bpy.context.scene.collection.objects.link(cam)
    assert refused(BoneTarget, cam, "Shin").names == ("Flat",)
    values = np.array([[1.0, 0, 0, 0], [0.0, 0, 0, 0]])
    p = refused(curves.rotations_to_quaternions, "rotation_quaternion", "QUATERNION", values, [3.0, 7.5])
    assert p.names == ("rotation_quaternion", "frame 7.5")
    cam.scale = (1, 0, 1)                                       # a world scale of 0: no rotation there
    p = refused(depsgraph.evaluated_rotations, [Target(cam)], [4.0])
    assert p.names == ("Flat", "frame 4")


def test_compare_refusals_name_the_target():
    cam = keyed_camera("Solo", mode="XYZ")
    cam.qflight.keys.add().frame = 1.0                         # one key pose: Compare needs two
    p = refused(build_twins, Target(cam), CompareOptions())
    assert p.sentence.startswith("'Solo' has 1 key pose:") and p.names == ("Solo",)
    plain = bpy.data.objects.new("Still", None)
    bpy.context.scene.collection.objects.link(plain)
    plain.keyframe_insert("rotation_euler", frame=1)           # one rotation key
    assert refused(measure_flight, Target(plain), "SLERP", 4).names == ("Still",)


def test_output_refusals_name_the_setting_and_the_panels():
    twins = {"EULER": None, "SLERP": None, "SQUAD": None}
    p = refused(ClipRequest("/tmp/x.mp4", 1, 10, fps=0).validate, twins)
    assert p.sentence.startswith("frame rate 0/1 is not a frame rate") and p.names == ("fps", "fps_base")
    p = refused(ClipRequest("/tmp/x.mp4", 1, 10, panels=["SLERP", "BEZIER"]).validate, twins)
    assert p.names == ("bezier",)


def test_bake_and_pose_refusals_name_the_target_and_the_frame():
    from addon.blender.bake import bake as bake_lib, flight_action
    from addon.blender.poses import capture, key_list
    from addon.operation_options import BakeOptions
    empty = bpy.data.objects.new("Empty Cam", None)
    bpy.context.scene.collection.objects.link(empty)
    p = refused(bake_lib.prepare, Target(empty), BakeOptions())                 # no key poses yet
    assert p.sentence.startswith("'Empty Cam' has no key poses") and p.names == ("Empty Cam",)
    assert refused(capture.capture, Target(empty)).names == ("Empty Cam",)      # nothing keyed
    assert refused(flight_action.restore, Target(empty)).names == ("Empty Cam",)
    cam = keyed_camera("Zero")
    pose = cam.qflight.keys.add()
    pose.frame, pose.rotation = 12.5, (0.0, 0.0, 0.0, 0.0)
    assert refused(key_list.key_poses_with_turns, Target(cam)).names == ("frame 12.5",)
