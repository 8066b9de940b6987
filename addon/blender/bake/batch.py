"""Several targets in one step (the selected bones of an armature): all checked, then all baked.

Every target's refusals are found before anything is written, so a refused bone leaves
every bone as it was; the operator's one undo step then covers the whole batch.
"""

from ...problems import raise_refusals
from ..poses.key_list import key_poses
from ..stack import checks, planner
from .bake import bake

__all__ = ["check_bakeable", "bake_all"]


def check_bakeable(target):
    """Raise ``ValueError`` (``Refused``) when ``target`` cannot be baked; nothing is written."""
    raise_refusals([checks.editable_problem(target)])
    frames, locs, _, _ = key_poses(target)
    if len(frames) == 0:
        raise ValueError(f"'{target.name}' has no key poses: capture them from its animation "
                         "or add them first")
    raise_refusals(planner.plan_bake(target, locs).problems)


def bake_all(jobs, progress=None):
    """Bake each ``(target, options)`` of ``jobs``; all are checked first. Returns the
    :class:`~.bake.BakeResult` of each, in order."""
    if len(jobs) > 1:
        for target, _ in jobs:
            check_bakeable(target)
    return [bake(target, options, progress) for target, options in jobs]
