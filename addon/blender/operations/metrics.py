"""Export Metrics: the comparison's twins measured again and written as JSON, CSV and PNG plots."""

import json
from dataclasses import dataclass, field

import bpy

from ... import files
from ...operation_options import CompareOptions
from ...problems import refusal
from ..compare import measure, twins as twin_lib
from ..output import metrics_files
from .result import REFUSED, Result, refused

__all__ = ["MetricsOptions", "MetricsResult", "op"]


@dataclass(frozen=True)
class MetricsOptions:
    """``filepath``: the .json to write (``//`` is the open file's folder; a folder means
    ``metrics.json`` in it), NAME.csv and, with ``plots``, NAME_*.png beside it. ``option``
    names the path in a refusal."""

    filepath: str
    plots: bool = True
    option: str = "File Path"


@dataclass
class MetricsResult(Result):
    """``paths``: the files written; ``document``: the metrics they hold (stored for the Flight tab)."""

    target: object = None
    paths: list = field(default_factory=list)
    document: dict = None


def op(targets, options):
    """Measure the comparison twins of ``targets[0]`` again and write the files ``options`` names."""
    target = targets[0]
    settings = target.settings
    if not settings.comparison:
        return refused(MetricsResult, refusal(f"'{target.name}' has no comparison: run Compare first"))
    try:
        path = files.blend_relative(options.filepath, bpy.data.filepath, options.option)
        files.metrics_outputs(path, options.option, options.plots)
    except REFUSED as exc:
        return refused(MetricsResult, exc)
    stored = json.loads(settings.comparison)
    twins = twin_lib.twins_of(target.name)
    if set(twins) != set(stored["twins"]):
        return refused(MetricsResult, refusal("The comparison twins are gone: run Compare again"))
    request = CompareOptions(stored["euler_order"], settings.location_interpolation,
                             stored["samples_per_frame"], stored["gimbal_margin_deg"])
    try:
        metrics, times, evaluated, views = measure.measure_twins(twins, stored["key_frames"], request,
                                                                 stored.get("key_turns_deg"))
        doc = metrics_files.remeasured_document(stored, metrics)
        paths = metrics_files.write_metrics(doc, evaluated, views, times, path, options.plots)
    except REFUSED as exc:
        return refused(MetricsResult, exc)
    settings.comparison = json.dumps(doc)             # the panel shows what the files say
    return MetricsResult(target=target, paths=list(paths), document=doc)
