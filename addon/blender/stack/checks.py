"""Checks of a target's stack, each returning :class:`~addon.problems.Problem` values (or None).

Linked data and tweak mode, Euler orders that constraints borrow from the target,
animated delta rotations, a keyed rotation mode, F-curve modifiers and extrapolation
on the channels a bake replaces, solo NLA tracks, an action or NLA strip that blends
where a sign change of its keys would show, strip actions other IDs share, Time
Stretching, and targets Blender does not evaluate. :mod:`.planner` gathers them per operation.
"""

import bpy

from ... import core
from ...problems import Refused, refusal, warning

__all__ = ["BORROWED_ORDER", "editable_problem", "linked_problem", "borrowed_order_problem", "animated_delta_problem", "keyed_mode",
           "curve_warnings", "solo_problem", "blended_action_problem", "strip_problem", "time_problem",
           "evaluation_problem", "refuse_unevaluated"]

# Constraints whose "Default" Euler order is the owner's rotation mode (XYZ in
# quaternion or axis-angle mode): attribute holding that order, per type.
BORROWED_ORDER = {"LIMIT_ROTATION": "euler_order", "COPY_ROTATION": "euler_order", "TRANSFORM": "to_euler_order"}
_DELTA_ROTATION = ("delta_rotation_euler", "delta_rotation_quaternion")
_REPLACED = ("rotation_euler", "rotation_quaternion", "rotation_axis_angle")


def _linked(idb):
    return idb is not None and (idb.library is not None or idb.override_library is not None)


def linked_problem(target):
    """A refusal when ``target``'s own data-block is linked from a library or an override (its
    settings, key poses included, cannot be written), or None."""
    idb = target.id
    if _linked(idb):
        kind = "linked from a library" if idb.library else "a library override"
        return refusal(f"'{target.name}' is {kind} and cannot be edited: make it local first", target.name)
    return None


def editable_problem(target):
    """A refusal when ``target`` (or an action it uses) must not be written to, or None."""
    if (linked := linked_problem(target)) is not None:
        return linked
    ad = target.animation_data
    if ad is None:
        return None
    if ad.use_tweak_mode:
        return refusal(f"'{target.name}' is in NLA tweak mode: leave tweak mode first", target.name)
    s = target.settings
    for action in (ad.action, s.original_action if s.is_baked else None):
        if _linked(action):
            kind = "linked from a library" if action.library else "a library override"
            return refusal(f"the action '{action.name}' of '{target.name}' is {kind}: make it local first",
                           action.name)
    return None


def _order_matters(c):
    """Whether constraint ``c``'s result depends on its Euler order: not when a Limit Rotation limits no
    axis, a Copy Rotation copies every axis uninverted (replacing), or a Transformation maps to no rotation."""
    if c.type == "LIMIT_ROTATION":
        return c.use_limit_x or c.use_limit_y or c.use_limit_z
    if c.type == "COPY_ROTATION":
        whole = c.use_x and c.use_y and c.use_z and not (c.invert_x or c.invert_y or c.invert_z)
        return not (whole and getattr(c, "mix_mode", "REPLACE") == "REPLACE")
    if c.type == "TRANSFORM":
        return c.map_to == "ROTATION"
    return True


def borrowed_order_problem(target, mode, action="a bake"):
    """A refusal when ``action`` cannot keep a constraint that reads ``target``'s Euler order (its
    'Default' order in Euler ``mode`` other than XYZ, which quaternion mode changes to XYZ)."""
    if mode not in core.ORDERS or mode == "XYZ":
        return None
    names = [c.name for c in target.owner.constraints if not c.mute and c.influence > 0
             and getattr(c, BORROWED_ORDER.get(c.type, ""), None) == "AUTO" and _order_matters(c)]
    if not names:
        return None
    return refusal(f"constraint {', '.join(repr(n) for n in names)} of '{target.name}' uses the object's Euler "
                   f"order (Default, now {mode}); {action} puts the object in quaternion mode, where Default means "
                   f"XYZ and the constraint would turn it differently: set the constraint's order to {mode} first",
                   *names)


def animated_delta_problem(target, curves, nla, action="a bake", mode=None):
    """A refusal when ``action`` cannot keep an animated delta rotation (keys in ``curves`` or the NLA
    channels ``nla``), or None: the delta is carried over as one static quaternion. Keys on
    ``delta_rotation_euler`` of a target in quaternion or axis-angle ``mode`` never apply."""
    mode = mode or target.rotation_mode
    paths = ("delta_rotation_quaternion",) if mode in ("QUATERNION", "AXIS_ANGLE") else _DELTA_ROTATION
    keyed = sorted(c for c in target.channels(curves) | set(nla) if c[0] in paths)
    if not keyed:
        return None
    names = [f"{p}[{i}]" for p, i in keyed]
    return refusal(f"{', '.join(names)} of '{target.name}' is animated: {action} carries the delta rotation over "
                   "as one static value and would move the key poses; remove the delta's keys (or key the rotation "
                   "instead) first", *names)


def keyed_mode(target, curves):
    """Whether the rotation mode is keyed in ``curves``."""
    return any(target.prop_of(fc) == "rotation_mode" and not fc.mute for fc in curves)


def curve_warnings(target, curves, write_location):
    """Warnings for what the baked curves no longer do: F-curve modifiers and extrapolation
    on the rotation channels the bake replaces (and on location when it writes a path),
    and a keyed rotation mode. ``curves`` are the user's own F-curves."""
    out = []
    if keyed_mode(target, curves):
        out.append(warning(f"the rotation mode of '{target.name}' is keyed: the flight is in quaternion mode "
                           "throughout (each key pose keeps what its mode gave)", "rotation_mode"))
    paths = _REPLACED + (("location",) if write_location else ())
    linear = []
    for fc in sorted((c for c in curves if target.prop_of(c) in paths and not c.mute),
                     key=lambda c: (target.prop_of(c), c.array_index)):
        name = f"{target.prop_of(fc)}[{fc.array_index}]"
        mods = [m.type.replace("_", " ").title() for m in fc.modifiers if not m.mute]
        if mods:
            out.append(warning(f"the {', '.join(mods)} modifier on {name} no longer applies after the bake: the "
                               "baked curve replaces its motion (the key poses keep it)", name))
        if fc.extrapolation != "CONSTANT" and not mods:
            linear.append(name)
    if linear:
        out.append(warning(f"{', '.join(linear)} extrapolate{'s' if len(linear) == 1 else ''} linearly beyond "
                           "the keys: the bake holds the first and last key poses there", *linear))
    return out


def solo_problem(target, action="a bake"):
    """A refusal when ``action`` cannot show on ``target`` while one of its NLA tracks is solo
    (Blender then ignores the active action), or None."""
    ad = target.animation_data
    solo = next((t.name for t in (ad.nla_tracks if ad and ad.use_nla else ()) if t.is_solo), None)
    if solo is None:
        return None
    return refusal(f"NLA track '{solo}' of '{target.name}' is solo, so Blender ignores the active action where "
                   f"{action} writes its rotation: turn off the track's solo (or push the animation into it) first",
                   solo)


def blended_action_problem(target, action="Fix Quaternion Flips"):
    """A refusal when Blender blends ``target``'s action over its NLA other than Replace at influence 1, so
    that negating the action's quaternion keys would change the rotation at them, or None. The NLA blends
    the action whenever an unmuted track holds a strip (muted strips too), unless a track is solo (then
    the action is not evaluated at all)."""
    ad = target.animation_data
    if ad is None or not ad.use_nla or any(t.is_solo for t in ad.nla_tracks):
        return None
    track = next((t for t in ad.nla_tracks if not t.mute and len(t.strips)), None)
    if track is None or (ad.action_blend_type == "REPLACE" and ad.action_influence >= 1.0):
        return None
    return refusal(f"the action of '{target.name}' blends ({ad.action_blend_type.title()}, influence "
                   f"{ad.action_influence:g}) over NLA track '{track.name}': negating its keys would change the "
                   f"blended rotation; {action} needs Replace at influence 1", track.name)


def _strip_users(target, strip):
    """The IDs other than ``target``'s that use ``strip``'s action (its slot on 4.4+): quoted names, or a count."""
    slot = getattr(strip, "action_slot", None)
    if slot is not None:
        return [f"'{u.name}'" for u in slot.users() if u != target.id]
    action, ad = strip.action, target.animation_data          # 4.2: the action's users, less this ID's
    own = (ad.action == action) + sum(s.action == action for t in ad.nla_tracks for s in t.strips)
    count = action.users - int(action.use_fake_user) - own
    if count <= 0:
        return []
    names = [f"'{o.name}'" for o in bpy.data.objects if o != target.id and o.animation_data is not None
             and (o.animation_data.action == action
                  or any(s.action == action for t in o.animation_data.nla_tracks for s in t.strips))]
    return names or [f"{count} other user{'s' if count > 1 else ''}"]


def strip_problem(target, track, strip, action="Fix Quaternion Flips"):
    """A refusal when ``action`` cannot negate the quaternion keys of the action in NLA ``strip`` of ``track``:
    it is linked, blends where a sign change shows (not Replace or Combine at full influence), or another ID
    uses it too; or None."""
    act, where = strip.action, f"NLA track '{track.name}' strip '{strip.name}'"
    if _linked(act):
        kind = "linked from a library" if act.library else "a library override"
        return refusal(f"the action '{act.name}' of {where} of '{target.name}' is {kind}: make it local first",
                       act.name)
    blends = [strip.blend_type.title()] if strip.blend_type not in ("REPLACE", "COMBINE") else []
    blends += ["animated influence"] if strip.use_animated_influence else []
    if strip.blend_in or strip.blend_out:
        blends.append(f"blends in {strip.blend_in:g}, out {strip.blend_out:g} frames")
    if blends:
        return refusal(f"{where} of '{target.name}' blends ({', '.join(blends)}): negating its keys would change "
                       f"the blended rotation; {action} needs Replace or Combine at full influence", strip.name)
    others = _strip_users(target, strip)
    if others:
        users = ", ".join(others[:3]) + (" …" if len(others) > 3 else "")
        return refusal(f"the action '{act.name}' of {where} is also used by {users}: "
                       f"{action} edits only an action '{target.name}' alone uses; make it single-user first",
                       act.name)
    return None


def time_problem(action="a bake"):
    """A refusal when ``action`` cannot keep key poses while the scene remaps time (Time Stretching)."""
    r = bpy.context.scene.render
    if r.frame_map_old == r.frame_map_new:
        return None
    return refusal(f"the scene remaps time (Time Stretching {r.frame_map_old} → {r.frame_map_new}), so key times "
                   f"and scene frames differ and {action} would miss the key poses: set Time Stretching's old and "
                   "new equal first", "frame_map_old", "frame_map_new")


def evaluation_problem(target):
    """A refusal when Blender does not evaluate ``target`` (so its animation cannot be read), or None."""
    if target.is_evaluated(bpy.context.evaluated_depsgraph_get()):
        return None
    return refusal(f"Blender does not evaluate '{target.name}' (it is disabled in viewports, or its collection is "
                   "hidden or excluded from the view layer), so its animation cannot be read: enable it first",
                   target.name)


def refuse_unevaluated(target):
    """Raise :class:`~addon.problems.Refused` when Blender does not evaluate ``target``."""
    problem = evaluation_problem(target)
    if problem:
        raise Refused([problem])
