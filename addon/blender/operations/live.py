"""Live: the flight follows the user's keys (docs/live.md).

Turning Live on captures and bakes once and parks the target in the live layout
(:mod:`addon.blender.bake.live`: the user's action active, the flight in the NLA beneath).
:func:`refresh` is the re-bake after an edit: capture and bake with the target's settings, the
same operations as the Flight tab's buttons (:mod:`.capture`, :mod:`.bake`). A refused re-bake
leaves the last good flight playing; its problem is stored once (the digest of what was refused is
kept, so it is not tried again until the next edit). The UI calls :func:`pending` from a depsgraph
handler and :func:`refresh_all` from a timer; tests call them directly.
"""

from dataclasses import dataclass, field

import bpy

from ...problems import refusal
from ..animation.target import Target
from ..bake import live
from ..stack.original import user_rotation_mode
from . import bake as bake_op, capture as capture_op
from .result import Result, refused, store_problems

__all__ = ["LiveResult", "op", "refresh", "refresh_all", "pending", "live_targets", "busy"]

OPERATION = "Live"
_state = {"busy": False}


@dataclass
class LiveResult(Result):
    """``targets`` switched (``op``) or re-baked (``refresh``)."""

    targets: list = field(default_factory=list)


def busy():
    """True while a live re-bake runs (the handler ignores the updates it causes)."""
    return _state["busy"]


def _unfit(target):
    if target.kind != "OBJECT":
        return refusal(f"'{target.name}': Live works on objects for now, not on pose bones", target.name)
    if user_rotation_mode(target) != "QUATERNION":
        return refusal(f"'{target.name}': Live needs the object's own rotation mode to be Quaternion (keys "
                       f"set in {user_rotation_mode(target)} cannot be followed live yet)", target.name)
    return None


def _rebake(target):
    """Unpark, capture, bake, park; the result (refused: the last good flight parked again)."""
    _state["busy"] = True
    try:
        live.unpark(target)
        result = capture_op.op([target])
        if not result.refused:
            problems = result.problems
            result = bake_op.op([target])
            result.problems = problems + result.problems if not result.refused else result.problems
        if target.settings.is_baked:
            live.park(target)
        target.settings.live_fingerprint = live.user_fingerprint(target)
    finally:
        _state["busy"] = False
    return LiveResult(problems=[result.refusal] if result.refused else result.problems, targets=[target])


def op(targets, on=True):
    """Turn Live on (capture and bake once, then the live layout) or off (the flight stays as last
    baked, the flight action active) for every target of ``targets``."""
    targets = list(targets)
    if on:
        for target in targets:
            problem = _unfit(target)
            if problem is not None:
                return refused(LiveResult, problem)
        problems = []
        for target in targets:
            result = _rebake(target)
            if result.refused:
                return result
            target.settings.live = True
            problems += result.problems
        return LiveResult(problems=problems, targets=targets)
    for target in targets:
        live.unpark(target)
        target.settings.live = False
        target.settings.live_fingerprint = ""
    return LiveResult(targets=targets)


def live_targets():
    """The targets with Live on (objects of the open file)."""
    return [Target(ob) for ob in bpy.data.objects
            if getattr(ob, "qflight", None) is not None and ob.qflight.live and ob.library is None]


def pending(targets=None):
    """The live targets whose keys or settings changed since their last (re-)bake (cheap: a digest)."""
    targets = live_targets() if targets is None else targets
    return [t for t in targets if t.settings.live and live.user_fingerprint(t) != t.settings.live_fingerprint]


def refresh(target):
    """Re-bake a live ``target`` from its user's keys now; its problems are stored for the Flight tab."""
    result = _rebake(target)
    store_problems([target], result.problems, OPERATION)
    return result


def refresh_all():
    """Re-bake every live target whose keys changed; returns the results."""
    return [refresh(t) for t in pending()]
