"""Several targets in one step (the selected bones of an armature): all checked, then all baked.

Every target's refusals are found before anything is written, so a refused bone leaves
every bone as it was; the operator's one undo step then covers the whole batch.
"""

import time

from ...problems import raise_refusals
from .bake import above_tolerance, bake, dense_off, prepare
from .rotation_keys import measure_errors_deg

__all__ = ["check_bakeable", "bake_all"]


def check_bakeable(target, options):
    """Raise ``ValueError`` (``Refused``) when ``target`` cannot be baked with ``options``; nothing is
    written. Returns the :class:`~.bake.BakeStart` :func:`.bake.prepare` gave (a bake starts from it)."""
    prepared = prepare(target, options)
    raise_refusals(prepared.plan.problems)
    return prepared


def bake_all(jobs, progress=None, started=None):
    """Bake each ``(target, options)`` of ``jobs``; all are checked first. Returns the
    :class:`~.bake.BakeResult` of each, in order. ``started(i, target)``: called before each
    target's bake (a rig's progress line counts bones).

    The errors of the dense bakes of several distinct targets are measured together once all
    are written: the curves of bones at the same check times are read back and evaluated in
    one solve. (A target named twice is measured after each of its bakes.)
    """
    many = len(jobs) > 1
    prepared = [check_bakeable(target, options) if many else None for target, options in jobs]
    defer = many and len(set(target for target, _ in jobs)) == len(jobs)
    results = []
    for i, ((target, options), ready) in enumerate(zip(jobs, prepared)):
        if started is not None:
            started(i, target)
        results.append(bake(target, options, _naming(progress, target) if many else progress, not defer, ready))
    waiting = [(r, options) for r, (_, options) in zip(results, jobs) if r.unmeasured is not None]
    t0 = time.perf_counter()
    for (r, options), error in zip(waiting, measure_errors_deg([r.unmeasured for r, _ in waiting])):
        keys = r.unmeasured[1].keys.x
        r.max_error_deg, r.unmeasured = error, None
        if 0 < options.tolerance_deg < error:      # every sample keyed at a tolerance: more Subframes help
            r.warn(above_tolerance(error, options.tolerance_deg, keys, options.subframes))
        else:
            r.warn(dense_off(error, options, keys))
    share = (time.perf_counter() - t0) / max(len(waiting), 1)
    for r, _ in waiting:
        r.seconds += share
    return results


def _naming(progress, target):
    """``progress`` with each message prefixed by ``target``'s name (a batch says which bone)."""
    return None if progress is None else (lambda message: progress(f"{target.name}: {message}"))
