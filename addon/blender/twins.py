"""Comparison twins as true copies of the user's object, and their clean-up.

A twin is ``Object.copy()`` of the user's object: the same data, parent and parent
inverse, constraints, deltas, static channels, NLA tracks and drivers (those on a
rotation channel left out, since the twin's rotation is what is compared), with its
own copy of the user's original action. Only the rotation interpolation differs.
Twins are hidden from render, so they never change the user's render; the clip
code shows one at a time with :func:`render_only`.
"""

from contextlib import contextmanager

import bpy
import numpy as np

from .. import core
from . import fcurves, stack, stack_extra

__all__ = ["COLLECTION", "TWIN_ACTION", "copy_object", "twins_in", "remove_comparison", "render_only",
           "comparison_notes"]

COLLECTION = "Flight Comparison"
TWIN_ACTION = "qflight_twin_action"          # ID property marking actions made for twins
_ROTATION_DRIVEN = stack.ROTATION_PATHS + stack.DELTA_ROTATION_PATHS + ("rotation_mode",)


def twins_in(source_name=None):
    """Twin objects in the comparison collection (of ``source_name`` only, when given)."""
    coll = bpy.data.collections.get(COLLECTION)
    return [o for o in (coll.objects if coll else ()) if o.get("qflight_twin")
            and (source_name is None or o.get("qflight_twin_of") == source_name)]


def _own_action(action, name):
    """A copy of ``action`` (or a new empty action) marked as the twin's own."""
    own = action.copy() if action is not None else bpy.data.actions.new(name)
    own.name = name
    own.use_fake_user = False
    own[TWIN_ACTION] = True
    return own


def copy_object(obj, kind, label, coll):
    """A twin of ``obj`` named ``"<obj> <label>"`` in ``coll``, in the user's original state.

    A baked object is copied as it was before its bake (original action and slot,
    rotation mode, quaternion delta, static quaternion). The key poses are copied.
    """
    s = obj.qflight
    twin = obj.copy()
    twin.name = f"{obj.name} {label}"
    coll.objects.link(twin)
    twin["qflight_twin_of"], twin["qflight_twin"] = obj.name, kind
    twin.hide_render = True
    ad = twin.animation_data or twin.animation_data_create()
    copied = ad.action
    source = s.original_action if s.is_baked else (obj.animation_data.action if obj.animation_data else None)
    slot = (s.original_slot or None) if s.is_baked else fcurves.slot_identifier(obj)
    own = _own_action(source, f"{twin.name} Action")
    fcurves.assign_action(twin, own, slot)
    if copied is not None and copied not in (source, s.flight_action, own) and copied.users == 0:
        bpy.data.actions.remove(copied)           # an action Object.copy() duplicated
    for d in [d for d in ad.drivers if d.data_path in _ROTATION_DRIVEN]:
        ad.drivers.remove(d)
    for d in ad.drivers:                         # copied drivers read the user's rotation, not the twin's
        for t in (v.targets[0] for v in d.driver.variables if v.type == "SINGLE_PROP"):
            if t.id == twin and t.data_path.startswith(stack_extra.CHANGED):
                t.id = obj
    ad.action_blend_type, ad.action_influence = "REPLACE", 1.0
    mode = stack.user_rotation_mode(obj)
    if mode in core.ORDERS:                      # constraints keep the user's Euler order in any twin mode
        for con in twin.constraints:
            attr = stack_extra.BORROWED_ORDER.get(con.type)
            if attr and getattr(con, attr) == "AUTO":
                setattr(con, attr, mode)
    ts = twin.qflight
    if s.is_baked:
        stack.set_rotation_mode(twin, s.original_rotation_mode or twin.rotation_mode)
        twin.delta_rotation_quaternion = tuple(s.original_delta_quaternion)
        twin.rotation_quaternion = tuple(s.original_rotation_quaternion)
    ts.is_baked, ts.flight_action, ts.original_action, ts.original_slot = False, None, None, ""
    ts.comparison = ""
    ts.keys.clear()
    for pose in s.keys:
        p = ts.keys.add()
        p.frame, p.location, p.rotation, p.turn_deg = pose.frame, pose.location, pose.rotation, pose.turn_deg
    return twin


def set_delta(twin, delta, mode):
    """Give ``twin`` the delta rotation ``delta`` (4,) in rotation ``mode``."""
    if mode == "QUATERNION":
        twin.delta_rotation_quaternion = tuple(delta)
    elif mode in core.ORDERS:
        if not np.allclose(core.angle_between(stack.delta_quaternion(twin, mode), delta), 0.0, atol=1e-9):
            twin.delta_rotation_euler = tuple(core.to_euler(delta, mode))


def remove_comparison(source_name=None):
    """Remove the comparison twins (of ``source_name`` only, when given) and their actions;
    the collection goes with its last twin. The user's own actions are never removed."""
    coll = bpy.data.collections.get(COLLECTION)
    if coll is None:
        return
    doomed = twins_in(source_name)
    actions = set()
    for o in doomed:
        ad, s = o.animation_data, o.qflight
        actions |= {a for a in (ad.action if ad else None, s.flight_action, s.original_action) if a is not None}
        bpy.data.objects.remove(o)
    for a in actions:
        if a.get(TWIN_ACTION) and a.users - int(a.use_fake_user) <= 0:
            bpy.data.actions.remove(a)
    if not coll.objects and not coll.children:
        bpy.data.collections.remove(coll)


@contextmanager
def render_only(twin):
    """While in the block, ``twin`` is the one comparison twin that renders (for a clip panel)."""
    others = twins_in()
    keep = {o.name: o.hide_render for o in others}
    try:
        for o in others:
            o.hide_render = o != twin
        yield twin
    finally:
        for o in others:
            o.hide_render = keep[o.name]


def comparison_notes(obj):
    """What the twins of ``obj`` cannot show, or show differently: list of sentences."""
    notes = []
    constrained = stack.rotation_constraints(obj)
    if constrained:
        notes.append(f"constraints override the rotation of '{obj.name}' ({', '.join(constrained)}): "
                     "every twin turns alike, so the comparison shows no difference in rotation")
    driven = [f"{p}[{i}]" for p, i in stack.drivers(obj) if p in _ROTATION_DRIVEN]
    if driven:
        notes.append(f"the twins leave out the driver on {', '.join(driven)}: "
                     "they interpolate the key poses instead")
    nla = [f"{p}[{i}]" for p, i in stack.nla_channels(obj) if p in stack.ROTATION_PATHS]
    if nla:
        notes.append(f"the twins replace the NLA rotation ({', '.join(nla)}) between key poses")
    return notes
