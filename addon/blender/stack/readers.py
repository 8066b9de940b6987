"""Drivers anywhere in the file that read what a bake changes on a target."""

import bpy

from ...problems import refusal, warning
from ..animation.twin_marks import is_twin

__all__ = ["CHANGED", "channel_readers", "reader_problems"]

# What a bake changes on the target, so that a driver reading it reads something else.
CHANGED = ("rotation_euler", "rotation_axis_angle", "rotation_quaternion", "rotation_mode",
           "delta_rotation_quaternion")
_ANIMATED = ("objects", "cameras", "lights", "meshes", "materials", "shape_keys", "worlds", "scenes",
             "node_groups", "curves", "armatures")


def channel_readers(target, order):
    """Drivers anywhere in the file whose variables read a channel of ``target`` a bake changes
    (``order``: the user's rotation mode): list of ``(owner ID, "path[index]", what is read)``;
    twins are left out."""
    out = []
    paths = tuple(target.path(c) for c in CHANGED)
    for coll in (getattr(bpy.data, name) for name in _ANIMATED):
        for idb in coll:
            ad = getattr(idb, "animation_data", None)
            if ad is None or is_twin(idb):
                continue
            for d in (d for d in ad.drivers if not d.mute):
                read = next((c for c in paths if d.driver.use_self and idb == target.id
                             and f"self.{c}" in d.driver.expression), None)
                if read:                         # the driver's own object, as 'self' in the expression
                    out.append((idb, f"{d.data_path}[{d.array_index}]", f"self.{read}"))
                for var in d.driver.variables:
                    t = var.targets[0]
                    if t.id != target.id:
                        continue
                    if var.type == "TRANSFORMS" and t.bone_target != getattr(target, "bone_name", ""):
                        continue                 # another bone's transform, or the armature object's
                    if var.type == "SINGLE_PROP" and t.data_path.startswith(paths):
                        out.append((idb, f"{d.data_path}[{d.array_index}]", t.data_path))
                    elif (var.type == "TRANSFORMS" and t.transform_type.startswith("ROT_")
                          and t.rotation_mode == "AUTO" and order not in ("XYZ", "QUATERNION", "AXIS_ANGLE")):
                        out.append((idb, f"{d.data_path}[{d.array_index}]",
                                    f"its rotation in Auto Euler order ({order}, XYZ once in quaternion mode)"))
    return out


def reader_problems(target, order):
    """Problems of the drivers that read what a bake changes: on the target's own ID they would
    move its key poses (a refusal), elsewhere their value changes (warnings)."""
    readers = channel_readers(target, order)
    own = [f"{path} (reads {read})" for idb, path, read in readers if idb == target.id]
    # (a Transform Channel variable reading the rotation in Auto Euler order is listed too)
    if own:
        return [refusal(f"a driver on {', '.join(own)} of '{target.name}' reads a rotation channel the bake "
                        "replaces and would move the key poses: make the driver read the world transform (a "
                        "Transform Channel variable) first", *own)]
    return [warning(f"the driver on {path} of '{idb.name}' reads {read} of '{target.name}', which the baked flight "
                    "no longer animates that way (it turns by rotation_quaternion): that driver's value changes", path)
            for idb, path, read in readers]
