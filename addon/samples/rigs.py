"""Sample rigs, built by code: a character's arm (one bone keyed, or two) and a camera crane, the
bones keyed in quaternion mode (Blender's default for bones) and their key poses captured."""

import bpy
import numpy as np

from ..blender.animation.bone_target import BoneTarget
from ..blender.animation.keyframes import key_property
from ..blender.poses.capture import capture

__all__ = ["build_rig", "sample_key_count"]


def _edit_bones(rig, bones):
    """Add ``bones`` (name, head, tail, roll, parent name) to ``rig``'s armature in Edit Mode."""
    view_layer = bpy.context.view_layer
    view_layer.objects.active = rig
    with bpy.context.temp_override(active_object=rig, object=rig, view_layer=view_layer):
        bpy.ops.object.mode_set(mode="EDIT")
        eb = rig.data.edit_bones
        for name, head, tail, roll, parent in bones:
            b = eb.new(name)
            b.head, b.tail, b.roll = head, tail, roll
            if parent:
                b.parent, b.use_connect = eb[parent], tuple(eb[parent].tail) == tuple(head)
        bpy.ops.object.mode_set(mode="OBJECT")


def _on_bone(obj, rig, bone, location=(0, 0, 0), rotation=(0, 0, 0)):
    """Carry ``obj`` on ``bone`` of ``rig`` (parent type Bone: at the bone's tail, its Y along the bone)."""
    obj.parent, obj.parent_type, obj.parent_bone = rig, "BONE", bone
    obj.location, obj.rotation_euler = location, rotation
    return obj


def _limb(box, rig, bone, length, coll):
    return _on_bone(box(f"{bone} Flesh", (0, 0, 0), (0.16, length, 0.16), (0.85, 0.55, 0.4), coll), rig, bone,
                    (0, -length / 2, 0))


def build_rig(flight, scene, box):
    """Build the rig of sample ``flight`` (a :data:`..samples.flights.RIGS` flight) into ``scene``
    (shown in the window, with its environment); ``box(name, center, size, color, coll)`` makes a
    box. Returns the object the sample flies: the armature (its bone ``flight.bone`` keyed, or each
    of ``flight.bones``: name -> key quaternions) or,
    for the crane, the camera the keyed bone carries (the scene camera)."""
    coll = bpy.data.collections.new("Rig")
    scene.collection.children.link(coll)
    rig = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    coll.objects.link(rig)
    if flight.name == "camera_crane":
        _edit_bones(rig, [("Base", (0, 0, 0), (0, 0, 3), 0.0, None), ("Arm", (0, 0, 3), (0, 6, 3), 0.0, "Base")])
        _limb(box, rig, "Arm", 6.0, coll)
        cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
        cam.data.lens, cam.data.clip_end = 24, 3000
        coll.objects.link(cam)
        flown = _on_bone(cam, rig, "Arm", (0, 0, 0), (np.radians(75.0), 0, 0))
    else:
        rig.location = (0, 0, 2.0)
        _edit_bones(rig, [("Torso", (0, 0, 0), (0, 0, 1.4), 0.0, None),
                          ("UpperArm", (0.25, 0, 1.35), (0.95, 0.05, 1.3), 0.4, "Torso"),
                          ("Forearm", (0.95, 0.05, 1.3), (1.6, 0.0, 1.25), 0.4, "UpperArm")])
        _limb(box, rig, "Torso", 1.4, coll)
        _limb(box, rig, "UpperArm", 0.7, coll)
        _limb(box, rig, "Forearm", 0.65, coll)
        cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
        coll.objects.link(cam)
        cam.location, cam.rotation_euler = (1.0, -7.0, 4.0), (np.radians(80.0), 0, np.radians(8.0))
        flown = rig
    scene.camera = cam
    for name, quats in getattr(flight, "bones", {flight.bone: flight.quaternions}).items():
        pb = rig.pose.bones[name]
        pb.rotation_mode = "QUATERNION"
        key_property(pb, "rotation_quaternion", flight.frames, quats)
        capture(BoneTarget(rig, name))
    return flown


def sample_key_count(obj):
    """Key poses of a sample's flown object: its own, or those of the bones it is or rides."""
    rig = obj if obj.type == "ARMATURE" else obj.parent if obj.parent_type == "BONE" else None
    if rig is None or len(obj.qflight.keys):
        return len(obj.qflight.keys)
    return sum(len(pb.qflight.keys) for pb in rig.pose.bones)
