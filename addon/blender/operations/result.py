"""What every operation returns: its figures and its problems (refusals and warnings)."""

from dataclasses import dataclass, field

from ...problems import Problem, Refused, refusal, refusals, warning, warnings

__all__ = ["Result", "problem_of", "refused", "as_warnings", "REFUSED"]

# What the library raises for a refusal (a file error is one too).
REFUSED = (ValueError, OSError)


@dataclass
class Result:
    """An operation's outcome. ``problems``: a refusal (the work was not done; nothing changed)
    or the warnings of the work done, in the order they were found."""

    problems: list = field(default_factory=list)

    @property
    def refusal(self):
        """The refusal (a :class:`~addon.problems.Problem`), or None when the work was done."""
        found = refusals(self.problems)
        return found[0] if found else None

    @property
    def refused(self):
        return self.refusal is not None

    @property
    def warnings(self):
        return warnings(self.problems)


def _first_line(text, default):
    text = str(text).strip()
    return text.splitlines()[0] if text else default


def problem_of(exc):
    """The refusal an exception of the library stands for: a :class:`Refused`'s first problem, else
    the first line of its message."""
    if isinstance(exc, Problem):
        return exc
    if isinstance(exc, Refused) and exc.problems:
        return exc.problems[0]
    return refusal(_first_line(exc, type(exc).__name__))


def refused(result_type, why, **figures):
    """A ``result_type`` holding only the refusal ``why`` (an exception, a Problem or a sentence)."""
    problem = why if isinstance(why, Problem) else refusal(why) if isinstance(why, str) else problem_of(why)
    return result_type(problems=[problem], **figures)


def as_warnings(items, prefix=""):
    """``items`` (Problems or sentences) as warnings, each sentence after ``prefix``."""
    out = []
    for w in items:
        p = w if isinstance(w, Problem) else warning(str(w))
        out.append(Problem(p.severity, prefix + p.sentence, p.names) if prefix else p)
    return out
