"""Twin cameras that share a location path and differ only in rotation interpolation.

Blender's own interpolation is made by Blender itself (``keyframe_insert`` with its
default Bezier, auto-clamped handles; or the user's own Euler curves, copied), and
Quaternion Flight's by the bake. Every figure comes from what Blender evaluates.
"""

import bpy
import numpy as np

from .. import core
from ..core.metrics import flight_metrics, key_probe_times
from . import fcurves, flight, stack, stack_extra, world
from .native import euler_keys
from .twins import COLLECTION, comparison_notes, copy_object, remove_comparison, render_only, set_delta, twins_in

__all__ = ["COLLECTION", "TWINS", "CompareRequest", "build_twins", "twins_of", "evaluate_twin",
           "evaluate_twins", "measure_twins", "remove_comparison", "render_only", "comparison_notes",
           "twins_in"]

# kind -> label; the order is the order of panels and rows everywhere.
TWINS = {"EULER": "Euler", "QUATERNION": "Quaternion", "SLERP": "SLERP", "SQUAD": "SQUAD"}


class CompareRequest:
    def __init__(self, euler_order="XYZ", location_interpolation="SMOOTH", subframes=4, margin_deg=5.0,
                 euler_filter=False):
        if euler_order not in core.ORDERS:
            raise ValueError(f"unknown Euler order {euler_order!r}: use one of {', '.join(core.ORDERS)}")
        self.euler_order = euler_order
        self.location_interpolation = location_interpolation
        self.subframes = int(subframes)
        self.margin_deg = float(margin_deg)
        self.euler_filter = bool(euler_filter)


def twins_of(source_name):
    """The comparison twins of the object named ``source_name``: dict kind -> object."""
    coll = bpy.data.collections.get(COLLECTION)
    found = {}
    for o in (coll.objects if coll else ()):
        if o.get("qflight_twin_of") == source_name and o.get("qflight_twin") in TWINS:
            found[o["qflight_twin"]] = o
    return {k: found[k] for k in TWINS if k in found}


def _user_rotation_curves(obj, mode_wanted):
    """True when the user's own rotation curves, in rotation ``mode_wanted``, are the whole
    rotation (no driver or NLA beneath on a rotation or delta rotation channel): a twin
    then keeps them."""
    s = obj.qflight
    if s.is_baked:
        curves, mode = fcurves.action_fcurves(s.original_action, s.original_slot or None), s.original_rotation_mode
    else:
        curves, mode = fcurves.object_fcurves(obj), obj.rotation_mode
    path = "rotation_quaternion" if mode_wanted == "QUATERNION" else "rotation_euler"
    own = [fc for fc in curves if fc.data_path == path]
    others = [c for c in stack.drivers(obj) + list(stack.nla_channels(obj))
              if c[0] in stack.ROTATION_PATHS + stack.DELTA_ROTATION_PATHS]
    return mode == mode_wanted and bool(own) and not others


def euler_filter(obj):
    """Run Blender's own Discontinuity (Euler) Filter on ``obj``'s rotation curves.

    ``graph.euler_filter`` works on the Graph Editor's selected channels, so for the
    call one area of the window is switched to a Graph Editor and only ``obj`` is
    selected; the area type, selection and active object are put back afterwards.
    """
    ctx = bpy.context
    if ctx.window is None or ctx.window.screen is None or not ctx.window.screen.areas:
        raise ValueError("the Euler filter needs a window with an editor area")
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


def _new_twin(obj, kind, coll):
    """A true copy of ``obj`` in the comparison collection (see :mod:`.twins`)."""
    return copy_object(obj, kind, TWINS[kind], coll)


def build_twins(obj, request):
    """(Re)build the comparison twins of ``obj``. Returns dict kind -> twin.

    Every twin is a copy of the user's object (parent, constraints, deltas, static
    channels, NLA, drivers not on rotation) that differs only in how the rotation is
    interpolated between the key poses; at every key time each twin's world transform
    is the user's object's. Raises ``ValueError`` before changing anything when
    ``obj`` has fewer than two key poses or cannot be edited.
    """
    problem = stack.editable_problem(obj) or stack_extra.time_problem("Compare") or \
        stack_extra.solo_problem(obj, "Compare") or \
        stack_extra.animated_delta_problem(obj, stack.user_curves(obj), stack.nla_channels(obj), "Compare",
                                          stack.user_rotation_mode(obj))
    if problem:
        raise ValueError(problem)
    frames, locs, quats, _ = flight.key_poses(obj)
    if len(frames) < 2:
        raise ValueError(f"'{obj.name}' has {len(frames)} key pose{'s' if len(frames) != 1 else ''}: "
                         "Compare needs two or more (capture or add them first)")
    # The user's own curves where they are in the twin's mode and are the whole rotation:
    # then the twin is exactly the user's animation (hemisphere flips, hand-edited handles).
    keep_euler = _user_rotation_curves(obj, request.euler_order)
    keep_quat = _user_rotation_curves(obj, "QUATERNION")
    plan = stack.plan_bake(obj, locs)
    remove_comparison(obj.name)
    coll = bpy.data.collections.get(COLLECTION)
    if coll is None:
        coll = bpy.data.collections.new(COLLECTION)
        bpy.context.scene.collection.children.link(coll)
    # Bake densely (tolerance 0) at the measuring resolution, so that the baked twins are measured on their
    # exact curve, not on the kinks between per-frame linear keys. The location path
    # (when the bake writes one) is written once, the same way, for every twin.
    sub = request.subframes
    path = flight.key_poses_path(frames, locs - stack.delta_locations(obj, frames), request.location_interpolation)
    rotations = core.make_continuous(core.multiply(core.conjugate(plan.delta), quats))   # without the delta
    twins = {}
    for kind in TWINS:
        twin = _new_twin(obj, kind, coll)
        if kind in ("SLERP", "SQUAD"):
            flight.bake(twin, flight.BakeRequest(method=kind, location_interpolation=request.location_interpolation,
                                                 subframes=sub, tolerance_deg=0.0))
        else:
            fcurves.ensure_action(twin, f"{twin.name} Action")
            mode = request.euler_order if kind == "EULER" else "QUATERNION"
            if not (keep_euler if kind == "EULER" else keep_quat):
                # (delta rotation keys left here are ones the user's mode never applies: the others are refused)
                fcurves.remove_fcurves(twin, stack.ROTATION_PATHS + stack.DELTA_ROTATION_PATHS + ("rotation_mode",))
                stack.set_rotation_mode(twin, mode)
                set_delta(twin, plan.delta, mode)
                if kind == "EULER":
                    fcurves.key_property(twin, "rotation_euler", frames, euler_keys(rotations, mode))
                else:
                    fcurves.key_property(twin, "rotation_quaternion", frames, rotations)
            if kind == "EULER" and request.euler_filter:
                euler_filter(twin)
            if plan.write_location:              # a fresh path, as the bake writes it
                fcurves.remove_fcurves(twin, ("location",))
                flight.write_key_pose_path(twin, path)
        twins[kind] = twin
    return twins


def evaluate_twin(twin, times):
    """What the depsgraph evaluates for a twin's rotation at ``times``.

    Returns ``(quats (n, 4), euler (n, 3) or None, raw_norms (n,) or None)``: the
    twin's world orientation (after parents and constraints); for an Euler twin its
    own channel values, for a quaternion-mode twin the length of the per-channel
    interpolated quaternion before Blender normalizes it.
    """
    return evaluate_twins({"twin": twin}, times)["twin"]


def evaluate_twins(twins, times):
    """:func:`evaluate_twin` of every twin (dict kind -> twin) in one pass over ``times``."""
    out = {}
    for kind, (q, channel, path) in zip(twins, world.evaluated_rotations(list(twins.values()), times)):
        euler = channel if path == "rotation_euler" else None
        norms = np.linalg.norm(channel, axis=1) if path == "rotation_quaternion" else None
        out[kind] = (q, euler, norms)
    return out


def measure_twins(twins, key_frames, request):
    """Figures of every twin from what the depsgraph evaluates.

    Sampled on ``core.sample_grid(key_frames, request.subframes)``, plus the one-sided
    samples around each interior key that the velocity jumps are measured from.

    Returns
    -------
    metrics : dict kind -> figures (``core.metrics.flight_metrics``)
    times : ndarray (n,), the grid
    evaluated : dict kind -> ``(quats, euler, raw_norms)`` on the grid
    """
    kf = np.asarray(key_frames, dtype=np.float64)
    t = core.sample_grid(kf, request.subframes)
    probes = key_probe_times(kf)
    both = evaluate_twins(twins, np.concatenate([t, probes.ravel()]))
    n = len(t)
    evaluated = {k: (q[:n], None if e is None else e[:n], None if r is None else r[:n])
                 for k, (q, e, r) in both.items()}
    reference = evaluated["SQUAD"][0] if "SQUAD" in evaluated else None
    out = {}
    for kind, (q, euler, norms) in evaluated.items():
        m = flight_metrics(q, t, kf, reference, request.euler_order, request.margin_deg, euler,
                           norms if kind == "QUATERNION" else None,
                           key_probes=both[kind][0][n:].reshape(probes.shape + (4,)))
        m["name"] = twins[kind].name
        out[kind] = m
    return out, t, evaluated
