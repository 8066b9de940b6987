"""Capture: the target's own animation turned into key poses (one per keyed frame)."""

from dataclasses import dataclass, field

from ..poses import capture
from .result import REFUSED, Result, as_warnings, refused

__all__ = ["CaptureResult", "op"]


@dataclass
class CaptureResult(Result):
    """``counts``: the key poses captured from each of ``targets``, in order."""

    targets: list = field(default_factory=list)
    counts: list = field(default_factory=list)


def op(targets, options=None):
    """Capture the key poses of every target of ``targets`` in one step (``options``: none yet).
    When one is refused, every target keeps the key poses it had."""
    warnings = []
    try:
        counts = capture.capture_all(targets, warnings, named=len(targets) > 1)
    except REFUSED as exc:
        return refused(CaptureResult, exc)
    return CaptureResult(problems=as_warnings(warnings), targets=list(targets), counts=list(counts))
