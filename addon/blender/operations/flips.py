"""Fix Quaternion Flips: the user's own W, X, Y, Z keys made continuous by sign alone."""

from dataclasses import dataclass, field

from ..stack.flips import fix_flips, flipped_keys
from .result import REFUSED, Result, refused

__all__ = ["FlipsResult", "op"]


@dataclass
class FlipsResult(Result):
    """``frames``: for each of ``targets``, the scene frames of the keys negated (empty: no flip)."""

    targets: list = field(default_factory=list)
    frames: list = field(default_factory=list)


def op(targets, options=None):
    """Fix the quaternion flips of every target of ``targets`` (``options``: none yet). Every
    target is checked first: a refusal changes none of them."""
    targets = list(targets)
    try:
        for target in targets:
            flipped_keys(target)                 # the refusals, before any key is written
        frames = [fix_flips(t) for t in targets]
    except REFUSED as exc:
        return refused(FlipsResult, exc)
    return FlipsResult(targets=targets, frames=frames)
