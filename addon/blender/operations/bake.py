"""Bake: the key poses written as ordinary keyframes by SLERP or SQUAD (the original is kept)."""

from dataclasses import dataclass, field

import bpy

from ...operation_options import BakeOptions
from ...progress import Progress
from ..bake import batch
from ..bake.bake import STEPS
from .result import REFUSED, Result, as_warnings, refused

__all__ = ["BakeOutcome", "op", "requests", "steps"]


@dataclass
class BakeOutcome(Result):
    """``targets``, the :class:`~addon.operation_options.BakeOptions` each was baked with
    (``requests``) and its ``BakeResult`` (``results``: samples, rotation_keys, location_keys,
    max_error_deg, seconds, smoothing), in order."""

    targets: list = field(default_factory=list)
    requests: list = field(default_factory=list)
    results: list = field(default_factory=list)


def steps(targets):
    """How many times a bake of ``targets`` calls its ``progress``."""
    return STEPS * len(targets)


def requests(targets, options=None, overrides=None):
    """The options of each target: ``options`` (one :class:`BakeOptions` for all, or a list, one
    each), else each target's Flight settings with ``overrides`` (a dict of BakeOptions fields).
    Raises ``ValueError`` for a value out of range."""
    if options is None:
        return [BakeOptions.from_settings(t.settings, **(overrides or {})) for t in targets]
    if isinstance(options, BakeOptions):
        return [options] * len(targets)
    if len(options) != len(targets):
        raise ValueError(f"{len(options)} bake options for {len(targets)} targets")
    return list(options)


def _kind(targets):
    return "bones" if all(t.kind == "BONE" for t in targets) else "targets"


def _store(target, result):
    """The figures the Flight tab shows for ``target``'s bake."""
    s = target.settings
    s.last_keys, s.last_samples = result.rotation_keys, result.samples
    s.last_error_deg, s.last_time_ms = result.max_error_deg, result.seconds * 1e3
    smoothing = result.smoothing
    s.last_jitter_before = smoothing.jitter_before if smoothing else 0.0
    s.last_jitter_after = smoothing.jitter_after if smoothing else 0.0


def op(targets, options=None, progress=None, overrides=None):
    """Bake every target of ``targets`` (one step: all are checked before any is written).

    ``options``/``overrides``: see :func:`requests`. ``progress(message)``: called :func:`steps`
    times; headless, the bake's progress line is shown on stderr as well. Several targets'
    warnings name their target.
    """
    targets = list(targets)
    try:
        jobs = list(zip(targets, requests(targets, options, overrides)))
    except REFUSED as exc:
        return refused(BakeOutcome, exc)
    many = len(targets) > 1
    # Headless (Blender's bar is a no-op there) one progress line: a step per bone of a rig, else the
    # bake's own steps.
    shown = Progress(len(targets) if many else steps(targets)) if bpy.app.background else None

    def step(message):
        if progress is not None:
            progress(message)
        if shown is not None and not many:
            shown.step(message)

    def started(i, target):
        if shown is not None and many:
            shown.step(f"baking {len(targets)} {_kind(targets)}: {target.name}")
    try:
        results = batch.bake_all(jobs, step, started)
    except REFUSED as exc:
        if shown is not None:
            shown.clear()
        return refused(BakeOutcome, exc)
    if shown is not None and many:
        shown.finish(f"baked {len(targets)} {_kind(targets)}")
    problems = []
    for target, result in zip(targets, results):
        _store(target, result)
        problems += as_warnings(result.problems, f"'{target.name}': " if len(jobs) > 1 else "")
    return BakeOutcome(problems=problems, targets=targets, requests=[r for _, r in jobs], results=results)
