"""Measure Flight: the angular speed of the keyed rotation, re-interpolated as a bake would."""

from dataclasses import dataclass, field

from ... import options as ranges
from ..compare.flight_speed import measure_flight
from .result import REFUSED, Result, refused

__all__ = ["SpeedOptions", "SpeedResult", "op"]


@dataclass(frozen=True)
class SpeedOptions:
    """``method``: the interpolation to measure (None: the target's Flight method);
    ``samples_per_frame``: checked against :data:`addon.options.MEASURE_SAMPLES`."""

    method: str = None
    samples_per_frame: int = 4


@dataclass
class SpeedResult(Result):
    """``figures`` and the ``message`` that says them (stored for the Flight tab)."""

    target: object = None
    figures: dict = field(default_factory=dict)
    message: str = ""


def op(targets, options=None):
    """Measure the angular speed of ``targets[0]``'s keyed rotation."""
    options = options or SpeedOptions()
    target = targets[0]
    try:
        n = ranges.MEASURE_SAMPLES.check(options.samples_per_frame)
        figures, message = measure_flight(target, options.method or target.settings.method, n)
    except REFUSED as exc:
        return refused(SpeedResult, exc, target=target)
    target.settings.last_report = message
    return SpeedResult(target=target, figures=figures, message=message)
