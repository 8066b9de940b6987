"""What every operation returns: its figures and its problems (refusals and warnings)."""

from dataclasses import dataclass, field

from ..stack import checks
from ...problems import Problem, Refused, refusal, refusals, warning, warnings

__all__ = ["Result", "problem_of", "refused", "as_warnings", "store_problems", "NAMES_SEP", "REFUSED"]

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


NAMES_SEP = "\n"          # between the names of a stored problem (no sentence or name holds a line break)


def store_problems(targets, problems, operation=""):
    """Keep ``problems`` (the last operation's, named ``operation``) on each of ``targets`` for the
    Flight tab (``settings.last_problems``: severity, sentence, names joined by :data:`NAMES_SEP`).
    Of several targets' problems, one that starts with another target's name (``'NAME': ``, as
    :func:`as_warnings` prefixes them) is left off the others. A linked target (or a library
    override) keeps nothing: its data is not written to."""
    targets = list(targets)
    problems = [p if isinstance(p, Problem) else warning(str(p)) for p in problems if p is not None]
    for target in targets:
        if getattr(target, "id", None) is None or checks.linked_problem(target) is not None:
            continue                                            # linked: its data is not the file's to write
        others = tuple(f"'{t.name}': " for t in targets if t != target) if len(targets) > 1 else ()
        own = [p for p in problems if not (others and p.sentence.startswith(others))]
        try:
            s = target.settings
            s.last_problems.clear()
            s.last_operation = operation
            for p in own:
                item = s.last_problems.add()
                item.severity, item.sentence, item.names = p.severity, p.sentence, NAMES_SEP.join(p.names)
        except (AttributeError, TypeError, RuntimeError):      # linked, or no Flight settings registered
            continue
