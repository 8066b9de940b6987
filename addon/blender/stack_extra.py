"""More of the transform stack a bake must keep or speak about: Euler orders that
constraints borrow from the object, animated delta rotations and delta locations, a
keyed rotation mode, F-curve modifiers and extrapolation on the channels a bake
replaces, drivers that read what a bake changes, solo NLA tracks, Time Stretching,
objects Blender does not evaluate, and negative (mirrored) scale.
:func:`.stack.plan_bake`, Capture and Compare call these.
"""

import bpy
import numpy as np

from .. import core
from . import world

__all__ = ["BORROWED_ORDER", "borrowed_order_problem", "animated_delta_problem", "keyed_mode",
           "curve_warnings", "signed_columns", "key_delta_locations", "channel_readers", "readers_said",
           "evaluation_problem", "solo_problem", "time_problem"]

# Constraints whose "Default" Euler order is the owner's rotation mode (XYZ in
# quaternion or axis-angle mode): attribute holding that order, per type.
BORROWED_ORDER = {"LIMIT_ROTATION": "euler_order", "COPY_ROTATION": "euler_order", "TRANSFORM": "to_euler_order"}
_DELTA_ROTATION = ("delta_rotation_euler", "delta_rotation_quaternion")
_REPLACED = ("rotation_euler", "rotation_quaternion", "rotation_axis_angle")


def borrowed_order_problem(obj, mode, action="a bake"):
    """Why ``action`` cannot keep a constraint that reads ``obj``'s Euler order (its
    'Default' order in Euler ``mode`` other than XYZ, which quaternion mode changes to XYZ)."""
    if mode not in core.ORDERS or mode == "XYZ":
        return None
    names = [c.name for c in obj.constraints if not c.mute and c.influence > 0
             and getattr(c, BORROWED_ORDER.get(c.type, ""), None) == "AUTO"]
    if not names:
        return None
    return (f"constraint {', '.join(repr(n) for n in names)} of '{obj.name}' uses the object's Euler order "
            f"(Default, now {mode}); {action} puts the object in quaternion mode, where Default means XYZ and "
            f"the constraint would turn it differently: set the constraint's order to {mode} first")


def _channels(curves):
    return {(fc.data_path, fc.array_index) for fc in curves if not fc.mute}


def animated_delta_problem(obj, curves, nla, action="a bake", mode=None):
    """Why ``action`` cannot keep an animated delta rotation (keys in ``curves`` or the NLA
    channels ``nla``), or None: the delta is carried over as one static quaternion. Keys on
    ``delta_rotation_euler`` of an object in quaternion or axis-angle ``mode`` never apply."""
    mode = mode or obj.rotation_mode
    paths = ("delta_rotation_quaternion",) if mode in ("QUATERNION", "AXIS_ANGLE") else _DELTA_ROTATION
    keyed = sorted(c for c in _channels(curves) | set(nla) if c[0] in paths)
    if not keyed:
        return None
    names = ", ".join(f"{p}[{i}]" for p, i in keyed)
    return (f"{names} of '{obj.name}' is animated: {action} carries the delta rotation over as one static "
            "value and would move the key poses; remove the delta's keys (or key the rotation instead) first")


def keyed_mode(curves):
    """Whether the rotation mode is keyed in ``curves``."""
    return any(fc.data_path == "rotation_mode" and not fc.mute for fc in curves)


def curve_warnings(obj, curves, write_location):
    """Warnings for what the baked curves no longer do: F-curve modifiers and extrapolation
    on the rotation channels the bake replaces (and on location when it writes a path),
    and a keyed rotation mode. ``curves`` are the user's own F-curves."""
    out = []
    if keyed_mode(curves):
        out.append(f"the rotation mode of '{obj.name}' is keyed: the flight is in quaternion mode throughout "
                   "(each key pose keeps what its mode gave)")
    paths = _REPLACED + (("location",) if write_location else ())
    linear = []
    for fc in sorted((c for c in curves if c.data_path in paths and not c.mute),
                     key=lambda c: (c.data_path, c.array_index)):
        name = f"{fc.data_path}[{fc.array_index}]"
        mods = [m.type.replace("_", " ").title() for m in fc.modifiers if not m.mute]
        if mods:
            out.append(f"the {', '.join(mods)} modifier on {name} no longer applies after the bake: the baked "
                       "curve replaces its motion (the key poses keep it)")
        if fc.extrapolation != "CONSTANT" and not mods:
            linear.append(name)
    if linear:
        out.append(f"{', '.join(linear)} extrapolate{'s' if len(linear) == 1 else ''} linearly beyond "
                   "the keys: the bake holds the first and last key poses there")
    return out


def signed_columns(obj, times=None):
    """Signs that turn the unit columns of ``obj``'s local matrix into a rotation: the signs of
    its scale times delta scale (a mirrored object has an odd number of -1); (3,) from the
    current values, or (n, 3) evaluated at ``times`` (an animated scale may change sign)."""
    if times is None:
        scale = np.array(obj.scale) * np.array(obj.delta_scale)
    else:
        scale = (world.evaluated_values(obj, times, "scale", (3,))
                 * world.evaluated_values(obj, times, "delta_scale", (3,)))
    return np.where(scale < 0, -1.0, 1.0)


def solo_problem(obj, action="a bake"):
    """Why ``action`` cannot show on ``obj`` while one of its NLA tracks is solo (Blender then
    ignores the active action), or None."""
    ad = obj.animation_data
    solo = next((t.name for t in (ad.nla_tracks if ad and ad.use_nla else ()) if t.is_solo), None)
    if solo is None:
        return None
    return (f"NLA track '{solo}' of '{obj.name}' is solo, so Blender ignores the active action where "
            f"{action} writes its rotation: turn off the track's solo (or push the animation into it) first")


def time_problem(action="a bake"):
    """Why ``action`` cannot keep key poses while the scene remaps time (Time Stretching), or None."""
    r = bpy.context.scene.render
    if r.frame_map_old == r.frame_map_new:
        return None
    return (f"the scene remaps time (Time Stretching {r.frame_map_old} → {r.frame_map_new}), so key times and "
            f"scene frames differ and {action} would miss the key poses: set Time Stretching's old and new "
            "equal first")


def evaluation_problem(obj):
    """Why Blender does not evaluate ``obj`` (so its animation cannot be read), or None."""
    if obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).is_evaluated:
        return None
    return (f"Blender does not evaluate '{obj.name}' (it is disabled in viewports, or its collection is hidden "
            "or excluded from the view layer), so its animation cannot be read: enable it first")


def key_delta_locations(obj, frames, animated):
    """The delta location (K, 3) at each key time: evaluated when ``animated`` (keys, NLA or a
    driver on it), else the static value. Raises ``ValueError`` when Blender does not evaluate it."""
    if animated and evaluation_problem(obj):
        raise ValueError(evaluation_problem(obj))
    if animated:
        return world.evaluated_values(obj, frames, "delta_location", (3,))
    return np.tile(np.array(obj.delta_location, dtype=np.float64), (len(frames), 1))


# What a bake changes on the object, so that a driver reading it reads something else.
CHANGED = ("rotation_euler", "rotation_axis_angle", "rotation_quaternion", "rotation_mode",
           "delta_rotation_quaternion")
_ANIMATED = ("objects", "cameras", "lights", "meshes", "materials", "shape_keys", "worlds", "scenes",
             "node_groups", "curves", "armatures")


def channel_readers(obj, order):
    """Drivers anywhere in the file whose variables read a channel of ``obj`` a bake changes
    (``order``: the user's rotation mode): list of ``(owner ID, "path[index]", what is read)``;
    twins are left out."""
    out = []
    for coll in (getattr(bpy.data, name) for name in _ANIMATED):
        for idb in coll:
            ad = getattr(idb, "animation_data", None)
            if ad is None or idb.get("qflight_twin"):
                continue
            for d in (d for d in ad.drivers if not d.mute):
                read = next((c for c in CHANGED if d.driver.use_self and idb == obj
                             and f"self.{c}" in d.driver.expression), None)
                if read:                         # the driver's own object, as 'self' in the expression
                    out.append((idb, f"{d.data_path}[{d.array_index}]", f"self.{read}"))
                for var in d.driver.variables:
                    t = var.targets[0]
                    if t.id != obj:
                        continue
                    if var.type == "SINGLE_PROP" and t.data_path.startswith(CHANGED):
                        out.append((idb, f"{d.data_path}[{d.array_index}]", t.data_path))
                    elif (var.type == "TRANSFORMS" and t.transform_type.startswith("ROT_")
                          and t.rotation_mode == "AUTO" and order not in ("XYZ", "QUATERNION", "AXIS_ANGLE")):
                        out.append((idb, f"{d.data_path}[{d.array_index}]",
                                    f"its rotation in Auto Euler order ({order}, XYZ once in quaternion mode)"))
    return out


def readers_said(obj, order):
    """``(refusal or None, warnings)`` for the drivers that read what a bake changes: on the
    object itself they would move its key poses (refused), elsewhere they change (warned)."""
    readers = channel_readers(obj, order)
    own = [f"{path} (reads {read})" for idb, path, read in readers if idb == obj]
    # (a Transform Channel variable reading obj's rotation in Auto Euler order is listed too)
    if own:
        return (f"a driver on {', '.join(own)} of '{obj.name}' reads a rotation channel the bake replaces "
                "and would move the key poses: make the driver read the world transform (a Transform Channel "
                "variable) first"), []
    return None, [f"the driver on {path} of '{idb.name}' reads {read} of '{obj.name}', which the baked flight "
                  "no longer animates that way (it turns by rotation_quaternion): that driver's value changes"
                  for idb, path, read in readers]
