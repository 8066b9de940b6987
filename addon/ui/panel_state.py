"""What the Flight tab shows, worked out once per change and never per redraw.

A panel redraws on every mouse move over the sidebar, so :mod:`.ui` reads only
simple properties and these caches. Each cache entry is keyed by a cheap
fingerprint of what it depends on (the comparison record's text; the action, its
blending, the rotation mode, the bake state, the key poses, the counts of drivers,
NLA tracks and constraints), so the JSON is parsed and the F-curves are read again
only when one of those changed.
"""

import json

import numpy as np

from ..blender.animation.target import Target
from ..blender.compare.gimbal import near_gimbal_lock
from ..blender.compare.smoothing import smoothing_sentence
from ..blender.poses.key_list import key_poses
from ..blender.operations.result import NAMES_SEP
from ..blender.stack.planner import plan_bake
from .operators.select import named

__all__ = ["ComparisonView", "StackView", "ProblemsView", "comparison_view", "stack_view", "problems_view",
           "gimbal_warning", "clear"]

_comparisons = {}       # object pointer -> (record text, ComparisonView)
_stacks = {}            # object pointer -> (fingerprint, StackView)
_problems = {}          # settings owner pointer -> (fingerprint, ProblemsView)


class ComparisonView:
    """The comparison record as the tab shows it: table rows, verdicts, messages."""

    HEAD = ("Twin", "Peak °/fr", "Key jump", "Gimbal fr")

    def __init__(self, rows=(), verdicts=(), warnings=(), problem=None):
        self.rows = tuple(rows)                    # (twin, peak, key jump, gimbal frames) as text
        self.verdicts = tuple(verdicts)
        self.warnings = tuple(warnings)            # the record's own warnings, when it has any
        self.problem = problem                     # the record could not be read: why


def _number(m, key, fmt="{:.2f}"):
    value = m.get(key)
    return fmt.format(value) if isinstance(value, (int, float)) else "–"


def _parse(text):
    try:
        doc = json.loads(text)
        twins = doc["twins"]
        rows, verdicts = [], []
        for kind, m in twins.items():
            name = kind if kind in ("SLERP", "SQUAD") else kind.title()
            gimbal = _number(m, "gimbal_frame_count", "{:d}") if kind == "EULER" else "–"
            rows.append((name, _number(m, "peak_speed_deg_per_frame"),
                         _number(m, "max_key_velocity_jump_deg_per_frame"), gimbal))
            if m.get("verdict"):
                verdicts.append(str(m["verdict"]))
        if "smoothing" in doc:                   # a smoothed flight against the recording itself
            verdicts.append(smoothing_sentence(doc["smoothing"]))
        warnings = [str(w) for w in doc.get("warnings", ())]
        return ComparisonView(rows, verdicts, warnings)
    except (ValueError, KeyError, TypeError, AttributeError) as exc:
        return ComparisonView(problem=f"The stored comparison cannot be read ({exc.__class__.__name__}): "
                                      "run Compare again")


def comparison_view(obj):
    """The parsed comparison of ``obj`` (None when it has none), parsed once per record."""
    text = obj.qflight.comparison
    if not text:
        return None
    key = obj.as_pointer()
    hit = _comparisons.get(key)
    if hit is None or hit[0] != text:
        hit = _comparisons[key] = (text, _parse(text))
    return hit[1]


class StackView:
    """What the object's animation means for a bake: gimbal warning, and the planner's problems
    (:class:`~addon.problems.Problem`, refusals first) as sentences."""

    def __init__(self, gimbal=None, refusal=None, warnings=()):
        self.gimbal, self.refusal, self.warnings = gimbal, refusal, tuple(warnings)


def _pointer(idblock):
    return idblock.as_pointer() if idblock is not None else 0


def _key_pose_values(settings):
    """The key poses' frames, locations and rotations, read in bulk: one float32 array."""
    n = len(settings.keys)
    frames, loc, rot = (np.empty(k * n, dtype=np.float32) for k in (1, 3, 4))
    if n:
        settings.keys.foreach_get("frame", frames)
        settings.keys.foreach_get("location", loc)
        settings.keys.foreach_get("rotation", rot)
    return np.concatenate([frames, loc, rot])


def _fingerprint(obj):
    s = obj.qflight
    ad = obj.animation_data
    poses = _key_pose_values(s)
    anim = () if ad is None else (
        _pointer(ad.action), ad.use_tweak_mode, ad.action_blend_type, ad.action_influence, len(ad.drivers),
        tuple((t.mute, t.is_solo, len(t.strips)) for t in ad.nla_tracks))
    return (anim, obj.rotation_mode, tuple(obj.delta_rotation_euler), tuple(obj.delta_rotation_quaternion),
            tuple(obj.location), tuple(obj.delta_location), _pointer(obj.library), _pointer(obj.override_library),
            tuple((c.type, c.mute, c.influence) for c in obj.constraints),
            s.is_baked, _pointer(s.original_action), s.original_rotation_mode, poses.tobytes())


def _bone_fingerprint(target):
    """The fingerprint of a pose bone target: the armature's animation and the bone's own state."""
    rig, pb = target.id, target.owner
    s = pb.qflight
    poses = _key_pose_values(s)
    ad = rig.animation_data
    anim = () if ad is None else (
        _pointer(ad.action), ad.use_tweak_mode, ad.action_blend_type, ad.action_influence, len(ad.drivers),
        tuple((t.mute, t.is_solo, len(t.strips)) for t in ad.nla_tracks))
    return (anim, target.bone_name, pb.rotation_mode, tuple(pb.location), _pointer(rig.library),
            _pointer(rig.override_library), tuple((c.type, c.mute, c.influence) for c in pb.constraints),
            s.is_baked, _pointer(s.original_action), s.original_rotation_mode, poses.tobytes())


def _stack_of(obj, target=None):
    target = target or Target(obj)
    gimbal = near_gimbal_lock(target)
    try:
        _, locs, _, notes = key_poses(target)
    except ValueError as exc:                          # a NaN or zero key pose: what the bake would say
        return StackView(gimbal, str(exc))
    plan = plan_bake(target, locs)                     # the same list the bake reports
    return StackView(gimbal, plan.refusal, list(notes) + list(plan.warnings))


def stack_view(obj, target=None):
    """The :class:`StackView` of ``obj`` (or of the pose bone ``target``), read again only when its
    fingerprint changes."""
    bone = target is not None and target.kind == "BONE"
    key = (target.owner if bone else obj).as_pointer()
    fp = _bone_fingerprint(target) if bone else _fingerprint(obj)
    hit = _stacks.get(key)
    if hit is None or hit[0] != fp:
        hit = _stacks[key] = (fp, _stack_of(obj, target))
    return hit[1]


def gimbal_warning(obj):
    """:func:`addon.blender.compare.gimbal.near_gimbal_lock` of ``obj`` (cached with :func:`stack_view`)."""
    return stack_view(obj).gimbal


class ProblemsView:
    """The last operation's problems on a target (``settings.last_problems``): its name, and per
    problem ``(refuses, sentence, ((kind, name), ...))``, the names qflight.select_named selects."""

    def __init__(self, operation="", items=()):
        self.operation, self.items = operation, tuple(items)


_ICONS = {"BONE": "BONE_DATA", "CONSTRAINT": "CONSTRAINT", "CHANNEL": "GRAPH", "OBJECT": "OBJECT_DATA"}


def _problems_of(stored, obj, target, view_layer):
    items = []
    for severity, sentence_, names in stored[1]:
        found = ((n, named(obj, target, n, view_layer)) for n in dict.fromkeys(names.split(NAMES_SEP)) if n)
        items.append((severity == "REFUSAL", sentence_, tuple((_ICONS[f[0]], n) for n, f in found if f)))
    return ProblemsView(stored[0], items)


def problems_view(obj, target, view_layer):
    """The :class:`ProblemsView` of ``target`` (of the active object ``obj``), worked out again only
    when the stored problems, the target's action, drivers or constraints, or the objects change."""
    s, ad = target.settings, target.animation_data
    stored = (s.last_operation, tuple((p.severity, p.sentence, p.names) for p in s.last_problems))
    if not stored[1]:
        return ProblemsView()
    fp = (stored, _pointer(target.action), len(ad.drivers) if ad else 0, len(target.owner.constraints),
          _pointer(obj), len(view_layer.objects) if view_layer else 0)
    key = target.owner.as_pointer()
    hit = _problems.get(key)
    if hit is None or hit[0] != fp:
        hit = _problems[key] = (fp, _problems_of(stored, obj, target, view_layer))
    return hit[1]


def clear():
    """Forget every cached entry (on unregister, and when a file is loaded)."""
    _comparisons.clear()
    _stacks.clear()
    _problems.clear()
