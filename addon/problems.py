"""Refusals and warnings as values (plain Python, no bpy).

Every check of the library returns :class:`Problem` values instead of sentences: a
severity, the sentence the user reads, and what it names (the channel, constraint,
driver or frames). A planner gathers them in one list (``stack.planner``); operators,
the CLI and the Flight tab show that list one way (refusals as errors, warnings as
warnings). :class:`Refused` carries the refusals of a list when work cannot go on.
"""

from dataclasses import dataclass, field

__all__ = ["REFUSAL", "WARNING", "Problem", "Refused", "refusal", "warning", "refusals", "warnings",
           "raise_refusals", "sentences"]

REFUSAL, WARNING = "REFUSAL", "WARNING"


@dataclass(frozen=True)
class Problem:
    """One refusal or warning.

    Attributes
    ----------
    severity : ``REFUSAL`` (the work is not done, nothing changes) or ``WARNING`` (it is done; this is
        what it cannot keep)
    sentence : str, one line, what the user reads
    names : tuple of str, the channels, constraints, drivers or frames it names
    """

    severity: str
    sentence: str
    names: tuple = field(default=())

    def __post_init__(self):
        if self.severity not in (REFUSAL, WARNING):
            raise ValueError(f"problem severity {self.severity!r}: use {REFUSAL} or {WARNING}")
        if not self.sentence or "\n" in self.sentence:
            raise ValueError(f"a problem's sentence is one non-empty line, got {self.sentence!r}")

    @property
    def refuses(self):
        return self.severity == REFUSAL

    def __str__(self):
        return self.sentence


def refusal(sentence, *names):
    return Problem(REFUSAL, sentence, tuple(names))


def warning(sentence, *names):
    return Problem(WARNING, sentence, tuple(names))


def refusals(problems):
    return [p for p in problems if p is not None and p.refuses]


def warnings(problems):
    return [p for p in problems if p is not None and not p.refuses]


def sentences(problems):
    return [p.sentence for p in problems if p is not None]


class Refused(ValueError):
    """Work refused: ``problems`` are its refusals; ``str()`` is the first one's sentence."""

    def __init__(self, problems):
        self.problems = tuple(problems)
        super().__init__(self.problems[0].sentence if self.problems else "refused")


def raise_refusals(problems):
    """Raise :class:`Refused` when ``problems`` hold a refusal; else return their warnings."""
    found = refusals(problems)
    if found:
        raise Refused(found)
    return warnings(problems)
