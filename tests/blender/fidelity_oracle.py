"""The fidelity oracle: what the depsgraph evaluates, read with mathutils, and the
state of an object that a bake may touch, as plain values."""

import math
import re

import bpy
import pytest
from mathutils import Euler, Quaternion

from addon.blender.animation import actions
from flight_scene import curve_snapshot, run


def world(obj, times):
    """World matrices the depsgraph gives at ``times``: list of mathutils Matrix."""
    sc = bpy.context.scene
    keep = sc.frame_current, sc.frame_subframe
    out = []
    for t in times:
        whole = math.floor(t)
        sc.frame_set(whole, subframe=t - whole)
        dg = bpy.context.evaluated_depsgraph_get()
        out.append(obj.evaluated_get(dg).matrix_world.copy())
    sc.frame_set(keep[0], subframe=keep[1])
    return out


def angle_deg(p, q):
    """Angle of the rotation between quaternions p and q (mathutils), in [0, 180]."""
    a = math.degrees(p.rotation_difference(q).angle) % 360.0
    return min(a, 360.0 - a)


def delta_rotation(obj):
    """The delta rotation Blender applies in ``obj``'s rotation mode (mathutils Quaternion):
    the Euler delta in the object's Euler order, the quaternion delta, or none in axis-angle
    mode (Blender keeps no editable axis-angle delta)."""
    if obj.rotation_mode == "QUATERNION":
        return Quaternion(obj.delta_rotation_quaternion).normalized()
    if obj.rotation_mode == "AXIS_ANGLE":
        return Quaternion()
    return Euler(obj.delta_rotation_euler, obj.rotation_mode).to_quaternion()


def rotation_error_deg(a, b):
    return max(angle_deg(x.to_quaternion(), y.to_quaternion()) for x, y in zip(a, b))


def location_error(a, b):
    return max((x.translation - y.translation).length for x, y in zip(a, b))


def matrix_error(a, b):
    """Largest element difference of the rotation-and-scale parts (3×3) of matrices a and b."""
    return max(max(abs(x[i][j] - y[i][j]) for i in range(3) for j in range(3)) for x, y in zip(a, b))


def scale_error(a, b):
    return max((x.to_scale() - y.to_scale()).length for x, y in zip(a, b))


def state(obj):
    """Everything a bake may touch on ``obj``, as plain values."""
    bpy.context.scene.frame_set(bpy.context.scene.frame_current)
    ad = obj.animation_data
    out = dict(mode=obj.rotation_mode, rot=(tuple(obj.rotation_euler), tuple(obj.rotation_quaternion),
                                           tuple(obj.rotation_axis_angle)),
               deltas=(tuple(obj.delta_rotation_euler), tuple(obj.delta_rotation_quaternion),
                       tuple(obj.delta_location), tuple(obj.delta_scale)),
               loc=tuple(obj.location), scale=tuple(obj.scale), hide_render=obj.hide_render,
               constraints=[(c.type, c.mute) for c in obj.constraints],
               actions=sorted((a.name, a.use_fake_user) for a in bpy.data.actions
                              if not a.get("qflight_twin_action")),
               objects=sorted(o.name for o in bpy.data.objects if not o.get("qflight_twin")))
    data = obj.data
    if data is not None and data.animation_data is not None:      # a camera's lens, shift, ... keys
        out.update(data_action=data.animation_data.action.name if data.animation_data.action else None,
                   data_curves=curve_snapshot(actions.object_fcurves(data)))
    if ad is not None:
        out.update(action=ad.action.name if ad.action else None, slot=actions.slot_identifier(obj),
                   blend=(ad.action_blend_type, ad.action_influence),
                   curves=curve_snapshot(actions.object_fcurves(obj)),
                   drivers=[(d.data_path, d.array_index, d.driver.expression) for d in ad.drivers],
                   nla=[(t.name, [(s.name, s.action.name) for s in t.strips]) for t in ad.nla_tracks])
    return out


def refused(obj, op, message, **kw):
    before = state(obj)
    with pytest.raises(RuntimeError, match=re.escape(message)):
        run(op, obj, **kw)
    assert state(obj) == before


def assert_said(out, messages):
    """Each of ``messages`` was reported, and no other warning: a warning the case does
    not expect is as wrong as a missing one (the user reads both)."""
    for m in messages:
        assert m in out, f"expected the message {m!r} in:\n{out}"
    warnings = [line for line in out.splitlines() if line.startswith("Warning: ")]
    unexpected = [w for w in warnings if not any(m in w for m in messages)]
    assert not unexpected, f"unexpected warnings {unexpected} (expected only {list(messages)})"
    for m in messages:                                   # said once, not once per check that found it
        said = [w for w in warnings if m in w]
        assert len(said) <= 1, f"the warning {m!r} is said {len(said)} times:\n{out}"


def frames_around(times):
    return list(range(math.floor(min(times)) - 3, math.ceil(max(times)) + 4))
