"""Several targets in one step (the selected bones of an armature): all checked, then all baked.

Every target's refusals are found before anything is written, so a refused bone leaves
every bone as it was; the operator's one undo step then covers the whole batch.
"""

import time

from ...problems import raise_refusals
from ..poses.key_list import key_poses
from ..stack import checks, planner
from .bake import bake
from .rotation_keys import measure_errors_deg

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
    :class:`~.bake.BakeResult` of each, in order.

    The dense bakes' errors are measured together once all are written: the curves of
    bones at the same check times are read back and evaluated in one solve.
    """
    if len(jobs) > 1:
        for target, _ in jobs:
            check_bakeable(target)
    results = [bake(target, options, progress, measure=len(jobs) == 1) for target, options in jobs]
    waiting = [r for r in results if r.unmeasured is not None]
    t0 = time.perf_counter()
    for r, error in zip(waiting, measure_errors_deg([r.unmeasured for r in waiting])):
        r.max_error_deg, r.unmeasured = error, None
    share = (time.perf_counter() - t0) / max(len(waiting), 1)
    for r in waiting:
        r.seconds += share
    return results
