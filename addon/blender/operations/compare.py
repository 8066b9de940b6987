"""Compare: twins that differ only in rotation interpolation, built and measured."""

import json
from dataclasses import dataclass

import numpy as np

from ...operation_options import CompareOptions
from ...problems import refusal
from ..compare import build, measure, smoothing, twins as twin_lib
from ..output import metrics_files
from ..poses.key_list import flight_turns_deg, key_poses_with_turns
from .result import REFUSED, Result, refused

__all__ = ["CompareResult", "op", "request", "verdicts"]


@dataclass
class CompareResult(Result):
    """``document``: the comparison (as the Flight tab stores it: ``twins`` with each one's
    metrics and ``verdict``, and ``smoothing`` where Smooth is above 0)."""

    target: object = None
    options: CompareOptions = None
    document: dict = None


def request(target, overrides=None):
    """The :class:`CompareOptions` for ``target``: its location interpolation, with ``overrides``
    (a dict of CompareOptions fields). Raises ``ValueError`` for a value out of range."""
    kw = {"location_interpolation": target.settings.location_interpolation}
    kw.update(overrides or {})
    return CompareOptions(**kw)


def _run(target, options):
    twins = build.build_twins(target, options)
    frames = [p.frame for p in sorted(target.settings.keys, key=lambda p: p.frame)]
    _, _, quats, turns, _ = key_poses_with_turns(target)
    # how far the flight (and the user's animation) turns on each segment, full turns included
    turns_deg = flight_turns_deg(quats, np.concatenate([np.zeros((1, 3)), turns]))[1:].tolist()
    metrics, _, _, _ = measure.measure_twins(twins, frames, options, turns_deg)
    doc = metrics_files.comparison_document(target.name, options, frames, quats, metrics)
    doc["key_turns_deg"] = turns_deg
    if target.settings.smooth_deg > 0 and len(frames) >= 3:    # the smoothed flight against the recording
        doc["smoothing"] = smoothing.compare_smoothing(target, twins["SLERP"], options)
    target.settings.comparison = json.dumps(doc)
    return doc


def op(targets, options=None, overrides=None):
    """Compare the one target of ``targets``: ``options`` (:class:`CompareOptions`), else
    :func:`request` with ``overrides``. The comparison is stored for the Flight tab (and for
    Export Metrics and the clip); the warnings say what the twins cannot show."""
    if len(targets) != 1:
        return refused(CompareResult, refusal(f"Compare works on one bone at a time, not {len(targets)}: name one"))
    target = targets[0]
    try:
        options = options or request(target, overrides)
        doc = _run(target, options)
    except REFUSED as exc:
        return refused(CompareResult, exc, target=target)
    return CompareResult(problems=list(twin_lib.comparison_notes(target)), target=target, options=options,
                         document=doc)


def verdicts(document):
    """The lines that say what a comparison found: each twin's verdict, then the smoothing's."""
    lines = [m["verdict"] for m in document["twins"].values()]
    if "smoothing" in document:
        lines.append(smoothing.smoothing_sentence(document["smoothing"]))
    return lines
