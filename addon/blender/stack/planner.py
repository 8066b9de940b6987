"""The one planner of what an operation keeps, warns about or refuses on a target's stack.

:func:`plan_bake` reads the whole stack (:mod:`.sources`, :mod:`.checks`,
:mod:`.readers`) and gathers every :class:`~addon.problems.Problem` in one list, with
what the bake writes; :func:`capture_problems` and :func:`compare_problems` gather the
refusals of Capture and Compare. Callers raise the refusals
(:func:`addon.problems.raise_refusals`) and show the warnings.
"""

import numpy as np

from ...problems import refusal, refusals, warning, warnings
from ..animation.actions import action_fcurves
from . import checks, readers, smoothing_checks, sources
from .original import user_curves, user_delta, user_rotation_mode

__all__ = ["Plan", "plan_bake", "plan_smoothing", "smoothing_departure", "capture_problems", "compare_problems",
           "fix_flips_problems", "flip_strips"]


def _names(channels):
    return [f"{p}[{i}]" for p, i in channels]


class Plan:
    """What a bake of a target does to its stack.

    ``problems`` lists every refusal and warning (:class:`~addon.problems.Problem`);
    ``write_location`` says whether the bake writes the location path; ``delta`` is the
    quaternion delta (4,) the baked target carries (the user's delta, in quaternion form).
    """

    def __init__(self):
        self.problems = []
        self.write_location = True
        self.delta = np.array([1.0, 0.0, 0.0, 0.0])

    @property
    def refusal(self):
        """The first refusal's sentence, or None."""
        found = refusals(self.problems)
        return found[0].sentence if found else None

    @property
    def warnings(self):
        """The warnings' sentences, in the order they were found."""
        return [p.sentence for p in warnings(self.problems)]


def capture_problems(target):
    """Refusals of Capture on ``target``."""
    return [p for p in (checks.editable_problem(target), checks.evaluation_problem(target),
                        checks.time_problem("Capture")) if p]


def flip_strips(target):
    """The NLA strips Blender may evaluate for ``target`` (unmuted, on unmuted tracks, NLA on) whose action
    keys its ``rotation_quaternion``: list of ``(track, strip, curves)``, bottom track first."""
    ad = target.animation_data
    if ad is None or not ad.use_nla:
        return []
    out = []
    for track in (t for t in ad.nla_tracks if not t.mute):
        for strip in (s for s in track.strips if not s.mute and s.action is not None):
            slot = getattr(strip, "action_slot", None)
            curves = target.own(action_fcurves(strip.action, slot.identifier if slot else None), "rotation_quaternion")
            if curves:
                out.append((track, strip, curves))
    return out


def fix_flips_problems(target):
    """Refusals of Fix Quaternion Flips on ``target``. It edits the user's own action where that keys the
    quaternion (refused where the NLA blends the action so that its keys' signs show), else the actions of
    the NLA strips that do (:func:`flip_strips`; refused where one blends so, is linked, or another ID uses
    it too)."""
    editable = checks.editable_problem(target)
    if editable:
        return [editable]
    if target.own(user_curves(target), "rotation_quaternion"):
        return [p for p in (checks.blended_action_problem(target),) if p]
    return [p for track, strip, _ in flip_strips(target) for p in (checks.strip_problem(target, track, strip),) if p]


def compare_problems(target):
    """Refusals of Compare on ``target``."""
    mode = user_rotation_mode(target)
    return [p for p in (checks.editable_problem(target), checks.time_problem("Compare"),
                        checks.solo_problem(target, "Compare"),
                        checks.animated_delta_problem(target, user_curves(target), sources.nla_channels(target),
                                                      "Compare", mode)) if p]


def _writes_location(target, own, driven, nla, key_locations):
    location_sources = [c for c in driven if c[0] == "location"] + [c for c in nla if c[0] == "location"]
    if any(c[0] == "location" for c in own):
        return True
    if location_sources:
        return False
    s, o = target.settings, target.owner
    static = np.array(s.original_location if s.is_baked else o.location)
    if target.has_deltas:
        static = static + np.array(o.delta_location)
    return key_locations is not None and len(key_locations) > 0 and not np.allclose(key_locations, static, atol=1e-6)


def plan_bake(target, key_locations=None):
    """Read ``target``'s stack and decide how a bake keeps it (a :class:`Plan`).

    Refused: linked data, a driver on a channel the bake writes or on a driven Euler
    delta, an action that blends (not Replace at full influence) over NLA channels the
    bake writes, and what :mod:`.checks` and :mod:`.readers` refuse. Warned: drivers and
    NLA rotation the bake replaces, constraints that override the rotation, curve
    modifiers and extrapolation. The location path is written when the user's action keys
    location, or when nothing else animates it and ``key_locations`` (K, 3) move.
    """
    plan = Plan()
    editable = checks.editable_problem(target)
    if editable:
        plan.problems.append(editable)
        return plan
    mode = user_rotation_mode(target)
    plan.delta = user_delta(target)
    driven, nla, own = sources.drivers(target), sources.nla_channels(target), sources.user_channels(target)
    curves = user_curves(target)
    plan.problems += [p for p in (checks.time_problem(), checks.solo_problem(target),
                                  checks.borrowed_order_problem(target, mode),
                                  checks.animated_delta_problem(target, curves, nla, mode=mode)) if p]
    plan.problems += readers.reader_problems(target, mode)
    if refusals(plan.problems):
        return plan
    plan.write_location = _writes_location(target, own, driven, nla, key_locations)
    written = ("rotation_quaternion", "delta_rotation_quaternion", "rotation_mode")
    bad = [c for c in driven if c[0] in written]
    if mode not in ("QUATERNION", "AXIS_ANGLE"):
        bad += [c for c in driven if c[0] == "delta_rotation_euler"]
    if bad:
        plan.problems.append(refusal(
            f"a driver on {', '.join(_names(bad))} of '{target.name}' would override what the bake writes "
            "and move the key poses: remove or mute the driver first", *_names(bad)))
        return plan
    ad = target.animation_data
    beneath = [c for c in nla if c[0] in sources.ROTATION_PATHS or (plan.write_location and c[0] == "location")]
    if beneath and (ad.action_blend_type != "REPLACE" or ad.action_influence < 1.0):
        plan.problems.append(refusal(
            f"the action of '{target.name}' blends ({ad.action_blend_type.title()}, influence "
            f"{ad.action_influence:g}) with {', '.join(_names(beneath))} from NLA track '{nla[beneath[0]]}': "
            "a baked rotation would be blended too and miss the key poses; set the action's "
            "blending to Replace at influence 1 first", *_names(beneath)))
        return plan
    plan.problems += _replaced_warnings(target, plan, driven, nla, own)
    plan.problems += checks.curve_warnings(target, curves, plan.write_location)
    return plan


def plan_smoothing(target, plan, options, frames):
    """Add to ``plan`` what smoothing the key poses at ``frames`` (a recording) with ``options``
    (Smooth above 0) refuses or warns about (:mod:`.smoothing_checks`); returns ``plan``."""
    plan.problems += smoothing_checks.smoothing_problems(target.name, options, frames, plan.write_location)
    return plan


def smoothing_departure(options, measured_deg, frame):
    """After a smoothed bake: the warning when Blender's evaluation of it departs from the
    recording by more than Smooth (``measured_deg`` at ``frame``), as a list."""
    return [p for p in (smoothing_checks.departure_problem(options, measured_deg, frame),) if p]


def turn_detours(flight, times, curve):
    """After a SQUAD bake with Keyed timing of ``flight`` (:class:`addon.core.flight.Flight`): the
    warning when its curve (``curve`` (n, 4) at the check ``times``) travels more than half a turn
    more or less than a segment's turn past half a turn (:meth:`~addon.core.flight.Flight.detours`),
    naming the worst, as a list."""
    if flight.method != "SQUAD" or flight.timing != "KEYED" or times is None:
        return []
    found = flight.detours(curve, times)
    if not found:
        return []
    frames = flight.key_times
    i, travelled, turned = max(found, key=lambda f: abs(f[1] - f[2]))
    a, b = frames[i], frames[i + 1]
    others = len(found) - 1
    more = f" ({others} more segment{'s' if others > 1 else ''} too)" if others else ""
    return [warning(f"SQUAD turns {np.degrees(travelled):.0f}° between frames {a:g} and {b:g}, where the animation "
                    f"turns {np.degrees(turned):.0f}°: its tangents swing past the turn{more}; SLERP, or a key pose "
                    "in between, keeps it", f"frames {a:g}-{b:g}")]


def _replaced_warnings(target, plan, driven, nla, own):
    out = []
    replaced = [c for c in driven if c[0] in sources.ROTATION_PATHS]
    if replaced:
        out.append(warning(f"the driver on {', '.join(_names(replaced))} no longer applies after the bake "
                           "(quaternion mode): its motion between key poses is replaced by the baked rotation",
                           *_names(replaced)))
    nla_rot = [c for c in nla if c[0] in sources.ROTATION_PATHS]
    if nla_rot:
        out.append(warning(f"NLA track '{nla[nla_rot[0]]}' animates {', '.join(_names(nla_rot))}: the baked "
                           "rotation replaces its motion between key poses (the key poses keep it)",
                           *_names(nla_rot)))
    if plan.write_location:
        over = [c for c in nla if c[0] == "location" and c not in own]
        if over:
            out.append(warning(f"the baked location path overrides {', '.join(_names(over))} from NLA track "
                               f"'{nla[over[0]]}'", *_names(over)))
        loc_driven = [c for c in driven if c[0] == "location"]
        if loc_driven:
            out.append(warning(f"the driver on {', '.join(_names(loc_driven))} overrides the baked location path "
                               "(it keeps animating that channel)", *_names(loc_driven)))
    constrained = sources.rotation_constraints(target)
    if constrained:
        out.append(warning("constraints override the baked rotation: " + ", ".join(constrained), *constrained))
    return out
