"""Restore: the animation a bake replaced put back, exactly as it was."""

from dataclasses import dataclass, field

from ...problems import refusal
from ..bake import flight_action
from .result import REFUSED, Result, refused

__all__ = ["RestoreOptions", "RestoreResult", "op"]


@dataclass(frozen=True)
class RestoreOptions:
    """``only_baked``: of several targets (the selected bones), restore those with a bake and pass
    over the others (when none has one, each is refused as any target without a bake)."""

    only_baked: bool = False


@dataclass
class RestoreResult(Result):
    """``targets``: those whose original animation is back."""

    targets: list = field(default_factory=list)


def op(targets, options=None):
    """Put back the original animation of every target of ``targets``; refused, changing nothing,
    when one has no bake to restore."""
    options = options or RestoreOptions()
    targets = list(targets)
    if options.only_baked and len(targets) > 1:
        targets = [t for t in targets if t.settings.is_baked] or targets
    for target in targets:
        if not target.settings.is_baked:
            return refused(RestoreResult, refusal(f"'{target.name}' has no bake to restore", target.name))
    try:
        for target in targets:
            flight_action.restore(target)
    except REFUSED as exc:
        return refused(RestoreResult, exc)
    return RestoreResult(targets=targets)
