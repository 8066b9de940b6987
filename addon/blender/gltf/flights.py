"""The scene's baked flights, as the glTF export sees them: the target, its flight action, its own
rotation keys (the four ``rotation_quaternion`` F-curves, read as stored) and the objects a bone
flight carries."""

import bpy
import numpy as np

from ...core import fcurve_eval
from ..animation.bone_target import BoneTarget
from ..animation.curves import curve_keys
from ..animation.target import Target

__all__ = ["Flight", "scene_flights", "find"]


class Flight:
    """One baked flight. ``node``: ``(object name, bone name or None)``, as the exporter's hooks
    name it; ``keys``: four :class:`~addon.core.fcurve_eval.CurveKeys` (W, X, Y, Z) or None when the
    rotation is not four plain Bezier/linear quaternion curves; ``carried``: objects parented to the
    flight's bone (a camera on a crane), whose world rotation the flight turns."""

    def __init__(self, target):
        self.target = target
        self.node = (target.id.name, getattr(target, "bone_name", None))
        action = target.action
        self.action_name = action.name if action is not None else None
        self.tolerance_deg = float(target.settings.tolerance_deg)
        self.keys = self._read_keys()
        self.carried = []
        if target.kind == "BONE":
            self.carried = [o for o in target.id.children
                            if o.parent_type == "BONE" and o.parent_bone == target.bone_name]

    @property
    def name(self):
        return self.target.name

    def _read_keys(self):
        found = {fc.array_index: fc for fc in self.target.own(self.target.curves(), "rotation_quaternion")}
        if sorted(found) != [0, 1, 2, 3]:
            return None
        keys = [curve_keys(found[i]) for i in range(4)]
        if any(k is None for k in keys):
            return None
        x = keys[0].x
        # handle frames are stored per channel and may differ in their float32 rounding
        same = all(len(k.x) == len(x) and np.array_equal(k.x, x) and np.array_equal(k.interpolation, keys[0].interpolation)
                   and np.abs(k.lx - keys[0].lx).max() < 1e-3 and np.abs(k.rx - keys[0].rx).max() < 1e-3
                   for k in keys)
        return keys if same and len(x) >= 2 else None

    def stacked(self):
        """``(x, y (n, 4), lx (n, 4), ly, rx (n, 4), ry, bezier (n,) bool)`` of the four curves."""
        k = self.keys
        y, ly, ry, lx, rx = (np.column_stack([getattr(c, a) for c in k]).astype(np.float64)
                             for a in ("y", "ly", "ry", "lx", "rx"))
        bez = k[0].interpolation == fcurve_eval.INTERPOLATIONS["BEZIER"]
        return k[0].x.astype(np.float64), y, lx, ly, rx, ry, bez

    def plain(self):
        """Whether every key is Bezier or linear (CONSTANT segments have no CUBICSPLINE form)."""
        return self.keys is not None and bool(np.isin(self.keys[0].interpolation, (1, 2)).all())

    def played(self, frames):
        """Blender's own evaluation of the four curves at ``frames`` (bit for bit), not normalized."""
        return np.column_stack([fcurve_eval.evaluate(k, frames) for k in self.keys])


def scene_flights(scene=None):
    """The baked flights of ``scene`` (objects and pose bones with a flight baked in place)."""
    scene = scene or bpy.context.scene
    out = []
    for obj in scene.objects:
        s = getattr(obj, "qflight", None)
        if s is not None and s.is_baked:
            out.append(Flight(Target(obj)))
        if obj.type == "ARMATURE" and obj.pose is not None:
            for pb in obj.pose.bones:
                if getattr(pb, "qflight", None) is not None and pb.qflight.is_baked:
                    out.append(Flight(BoneTarget(obj, pb.name)))
    return out


def find(flights, obj_name, bone):
    return next((f for f in flights if f.node == (obj_name, bone)), None)
