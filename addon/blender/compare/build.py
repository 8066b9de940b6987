"""Building the comparison: twins that share a location path and differ only in rotation
interpolation.

Blender's own interpolation is made by Blender itself (``keyframe_insert`` with its
default Bezier, auto-clamped handles; or the user's own Euler curves, copied), and
Quaternion Flight's by the bake. Every figure comes from what Blender evaluates
(:mod:`.measure`).
"""

import bpy

from ... import core
from ...operation_options import BakeOptions
from ...problems import Refused, raise_refusals, refusal
from ..animation.actions import ensure_action, remove_fcurves
from ..animation.keyframes import key_property
from ..animation.twin_marks import COLLECTION, remove_comparison
from ..bake.bake import bake
from ..bake.location_path import key_poses_path, write_key_pose_path
from ..poses.key_list import key_poses
from ..stack import planner, sources
from ..stack.original import user_curves, user_rotation_mode
from .native import euler_keys
from .twins import TWINS, copy_object, set_delta

__all__ = ["build_twins", "euler_filter"]

_ROTATION_CHANNELS = sources.ROTATION_PATHS + sources.DELTA_ROTATION_PATHS + ("rotation_mode",)


def _user_rotation_curves(target, mode_wanted):
    """True when the user's own rotation curves, in rotation ``mode_wanted``, are the whole
    rotation (no driver or NLA beneath on a rotation or delta rotation channel): a twin
    then keeps them."""
    path = "rotation_quaternion" if mode_wanted == "QUATERNION" else "rotation_euler"
    own = target.own(user_curves(target), path)
    others = [c for c in sources.drivers(target) + list(sources.nla_channels(target))
              if c[0] in sources.ROTATION_PATHS + sources.DELTA_ROTATION_PATHS]
    return user_rotation_mode(target) == mode_wanted and bool(own) and not others


def euler_filter(obj):
    """Run Blender's own Discontinuity (Euler) Filter on ``obj``'s rotation curves.

    ``graph.euler_filter`` works on the Graph Editor's selected channels, so for the
    call one area of the window is switched to a Graph Editor and only ``obj`` is
    selected; the area type, selection and active object are put back afterwards.
    """
    ctx = bpy.context
    if ctx.window is None or ctx.window.screen is None or not ctx.window.screen.areas:
        raise Refused([refusal("the Euler filter needs a window with an editor area")])
    area = ctx.window.screen.areas[0]
    view_layer = ctx.view_layer
    view_layer.update()                    # the twins just removed and added are in its bases
    selected = [o for o in ctx.scene.objects if o is not None and o.select_get()]
    active, old_type = view_layer.objects.active, area.type
    try:
        for o in selected:
            o.select_set(False)
        obj.select_set(True)
        view_layer.objects.active = obj
        area.type = "GRAPH_EDITOR"
        region = next(r for r in area.regions if r.type == "WINDOW")
        with ctx.temp_override(area=area, region=region, space_data=area.spaces.active, active_object=obj,
                               selected_objects=[obj], selected_editable_objects=[obj]):
            bpy.ops.graph.select_all(action="SELECT")
            bpy.ops.graph.euler_filter()
    finally:
        area.type = old_type
        obj.select_set(False)
        for o in selected:
            o.select_set(True)
        view_layer.objects.active = active


def _native_twin(twin, kind, frames, rotations, plan, options, keep):
    """Key ``twin`` (a target) the way Blender interpolates natively: the user's own curves when
    ``keep``, else Blender's keying of the key poses in Euler (``options.euler_order``) or W/X/Y/Z."""
    ensure_action(twin.id, f"{twin.name} Action")
    mode = options.euler_order if kind == "EULER" else "QUATERNION"
    if not keep:
        # (delta rotation keys left here are ones the user's mode never applies: the others are refused)
        remove_fcurves(twin.id, tuple(twin.path(p) for p in _ROTATION_CHANNELS))
        twin.set_rotation_mode(mode)
        set_delta(twin, plan.delta, mode)
        if kind == "EULER":
            key_property(twin.owner, "rotation_euler", frames, euler_keys(rotations, mode))
        else:
            key_property(twin.owner, "rotation_quaternion", frames, rotations)
    if kind == "EULER" and options.euler_filter:
        euler_filter(twin.id)


def build_twins(target, options):
    """(Re)build the comparison twins of ``target`` with ``options``
    (:class:`addon.operation_options.CompareOptions`). Returns dict kind -> twin object.

    Every twin is a copy of the user's object (parent, constraints, deltas, static
    channels, NLA, drivers not on rotation) that differs only in how the rotation is
    interpolated between the key poses; at every key time each twin's world transform
    is the user's object's. Raises ``ValueError`` before changing anything when
    ``target`` has fewer than two key poses or cannot be edited.
    """
    raise_refusals(planner.compare_problems(target))
    frames, locs, quats, _ = key_poses(target)
    if len(frames) < 2:
        raise Refused([refusal(f"'{target.name}' has {len(frames)} key pose{'s' if len(frames) != 1 else ''}: "
                               "Compare needs two or more (capture or add them first)", target.name)])
    # The user's own curves where they are in the twin's mode and are the whole rotation:
    # then the twin is exactly the user's animation (hemisphere flips, hand-edited handles).
    keep = {"EULER": _user_rotation_curves(target, options.euler_order),
            "QUATERNION": _user_rotation_curves(target, "QUATERNION")}
    plan = planner.plan_bake(target, locs)
    remove_comparison(target.name)
    coll = bpy.data.collections.get(COLLECTION)
    if coll is None:
        coll = bpy.data.collections.new(COLLECTION)
        bpy.context.scene.collection.children.link(coll)
    # Bake densely (tolerance 0) at the measuring resolution, so that the baked twins are measured on their
    # exact curve, not on the kinks between per-frame linear keys. The location path
    # (when the bake writes one) is written once, the same way, for every twin.
    path = key_poses_path(frames, locs - sources.delta_locations(target, frames), options.location_interpolation)
    rotations = core.make_continuous(core.multiply(core.conjugate(plan.delta), quats))   # without the delta
    twins = {}
    for kind in TWINS:
        twin = copy_object(target, kind, TWINS[kind], coll)
        if kind in ("SLERP", "SQUAD"):
            bake(twin, BakeOptions(method=kind, location_interpolation=options.location_interpolation,
                                   subframes=options.subframes, tolerance_deg=0.0))
        else:
            _native_twin(twin, kind, frames, rotations, plan, options, keep[kind])
            if plan.write_location:              # a fresh path, as the bake writes it
                remove_fcurves(twin.id, (twin.path("location"),))
                write_key_pose_path(twin, path)
        twins[kind] = twin.id
    return twins
