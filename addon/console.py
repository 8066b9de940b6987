"""What Blender prints while the CLI runs an operator or saves a file (plain Python, no bpy).

In background mode Blender echoes every operator report on stdout (``Info: <verdict>``,
``Info: Saved copy as "<temporary name>"``, ``Warning: ...``, ``Error: ...``) and logs every
frame it renders (``Saved: '...png'``, ``Time: ...``, ``Fra:...``, ``Append frame 3`` on 4.2
and 4.5; 5.0's timestamped ``... render | ...`` lines). The CLI prints its own results, so
:func:`blender_reports` captures stdout at the file descriptor level (C ``printf``
included) around one call and sorts it (:func:`sort_lines`):

- ``Info:`` echoes are dropped (the CLI prints the result itself, once, with the final
  file names); ``Error:`` lines too (the error comes back as the exception the CLI prints
  as its one line);
- ``Warning:`` lines go to stderr as ``qflight: warning: ...``;
- the per-frame log (and blank lines) is HELD BACK: not printed, unless ``verbose``; the
  last :data:`TAIL` held lines are kept, so that when the block fails the CLI can print
  them above its error line (:func:`take_tail`, :func:`failure_lines`);
- so is Blender's ``Read blend: "<path>"`` (the CLI names the files it opens and saves);
- every other line is passed on to stdout unchanged.

With a log (``configure(log=PATH)``) everything Blender printed in each capture, unsorted,
is appended to that file, and only there (the terminal stays quiet). Set once with
:func:`configure`; every capture uses it. Output is sorted when the block ends.
"""

import collections
import contextlib
import ctypes
import os
import re
import sys
import tempfile

from . import files, names, progress

__all__ = ["TAIL", "warn", "configure", "settings", "classify", "sort_lines", "Sorted", "blender_reports",
           "Capture", "take_tail", "failure_lines"]

TAIL = 20                                     # held-back lines kept for a failure

try:
    _LIBC = ctypes.CDLL(None)                  # the process's own C library (POSIX dlopen(NULL))
except (OSError, TypeError):                   # Windows has no such handle: Python's flush only
    _LIBC = None

_FRAME_LOG = re.compile(r"""^(?:
      Fra:\d+\s                              # 4.2/4.5 render status, many per frame (Cycles, EEVEE)
    | Saved:\s'                              # 4.2/4.5: an image written
    | \s*Time:\s[\d:.]+\s\(Saving:           # 4.2/4.5: its render and saving time
    | (?:Video\s)?[Aa]ppend\sframe\s\d+      # a movie frame (4.2/4.5: Append, 5.0: Video append)
    | [\d:.]+\s+render\s+\|                  # 5.0: the timestamped render log, any of its lines
    | (?:[\d:.]+\s+blend\s+\|\s)?Read\sblend:\s   # a .blend opened (5.0 timestamps it too)
)""", re.X)

# An operator's report is "Info: ..."; the glTF exporter prints print('INFO', ...), and on every export
# says whether its Draco mesh compression library is there ("ERROR ... not available" on 4.2's wheel),
# which no export of ours asks for.
_DRACO = re.compile(r"^(?:INFO|ERROR) Draco mesh compression is ")

_settings = {"verbose": False, "log": None}
_recent = collections.deque(maxlen=TAIL)      # held-back lines of the current outermost capture
_state = {"depth": 0, "failed_tail": [], "warned": set()}


def _warn_once(text):
    """``qflight: warning: TEXT`` on stderr, once per command (Capture and Bake in one command
    find the same things: each is said once)."""
    if text in _state["warned"]:
        return
    _state["warned"].add(text)
    progress.clear_line()
    print(f"qflight: warning: {text}", file=sys.stderr, flush=True)


def warn(text):
    """A warning of the command's work (an operation's): ``qflight: warning: TEXT`` on stderr, once per
    command, as Blender's ``Warning:`` lines are."""
    _warn_once(text)


def configure(verbose=False, log=None, option="--log"):
    """Set, once per command, how every capture treats Blender's frame log (and forget any old tail).

    ``verbose``: print it as Blender does. ``log``: ``None``, an open text file, or a path
    (checked as the output ``option`` by :func:`addon.files.check_output`, its missing folders
    made, and the file emptied now); everything Blender prints inside captures goes there.
    Raises ``ValueError`` (one line) for a log path that cannot be written.
    """
    if isinstance(log, (str, os.PathLike)):
        log = files.check_output(os.fspath(log), option)
        os.makedirs(os.path.dirname(log), exist_ok=True)
        with open(log, "w", encoding="utf-8"):
            pass
    _settings.update(verbose=bool(verbose), log=log)
    _state["failed_tail"] = []                 # a new command: no tail left from an earlier one
    _state["warned"] = set()


def settings():
    """The current ``{"verbose": bool, "log": None | path | file}``."""
    return dict(_settings)


def _flush_all():
    sys.stdout.flush()
    sys.stderr.flush()
    if _LIBC is not None:
        with contextlib.suppress(AttributeError, OSError):
            _LIBC.fflush(None)                 # C stdio buffers (Blender's printf)


def classify(line):
    """``"info"``, ``"error"``, ``"warning"``, ``"frame"`` (the per-frame log), ``"blank"`` or ``"other"``."""
    if line.startswith(("Info: ", "INFO ")) or _DRACO.match(line):
        return "info"
    if line.startswith("Error: "):
        return "error"
    if line.startswith("Warning: "):
        return "warning"
    if not line.strip():
        return "blank"
    return "frame" if _FRAME_LOG.match(line) else "other"


Sorted = collections.namedtuple("Sorted", "out held warnings")
Sorted.__doc__ = "Captured lines sorted: ``out`` for stdout, ``held`` held back, ``warnings`` (text only)."


def sort_lines(text, verbose=False):
    """:class:`Sorted` lines of captured Blender output, by the rules in the module's doc.

    ``verbose``: the frame log and blank lines go to ``out`` (in order) instead of ``held``.
    Blank lines are never in ``held`` (they say nothing about a failure)."""
    out, held, warnings = [], [], []
    for line in text.splitlines():
        kind = classify(line)
        if kind in ("info", "error"):
            continue
        if kind == "warning":
            warnings.append(line[len("Warning: "):])
        elif kind == "other" or verbose:
            out.append(line)
        elif kind == "frame":
            held.append(line)
    return Sorted(out, held, warnings)


class Capture:
    """What :func:`blender_reports` yields: ``tail`` (the last held-back lines, up to ``keep``),
    ``failed`` (the block raised), ``held`` (how many lines were held back in all)."""

    def __init__(self, keep):
        self.tail, self.failed, self.held, self._keep = [], False, 0, keep

    def _add(self, lines):
        self.held += len(lines)
        self.tail = (self.tail + lines)[-self._keep:] if self._keep else []


def _to_log(log, text):
    if not text or log is None:
        return
    if isinstance(log, (str, os.PathLike)):
        with open(log, "a", encoding="utf-8") as f:
            f.write(text)
    else:
        log.write(text)
        log.flush()


def _sort(text, raw, cap, warn, verbose, log, fd):
    """The end of a capture: keep the tail, then log, print and warn (a nested capture hands all
    of it, unsorted, to the one around it)."""
    sorted_ = sort_lines(text, verbose=bool(verbose))
    cap._add(sorted_.held)
    if _state["depth"] > 1:
        if cap.failed:
            _state["failed_tail"] = list(cap.tail)
        os.write(fd, raw)
        return
    _recent.extend(sorted_.held)
    if cap.failed:
        _state["failed_tail"] = list(_recent)
    try:
        _to_log(log, text)
    except OSError as exc:
        sorted_.warnings.append(f"cannot write the log {log}: {exc.strerror or exc}")
    if sorted_.out or sorted_.warnings:
        progress.clear_line()                     # not into the middle of a progress line
    for line in sorted_.out:
        print(line)
    sys.stdout.flush()
    for w in sorted_.warnings:
        warn(w)


@contextlib.contextmanager
def blender_reports(warn=None, verbose=None, log=None, keep=TAIL):
    """Capture stdout (fd 1) for the block, then print it sorted (see the module's doc); yields a :class:`Capture`.

    ``warn(text)`` prints a warning; default: ``qflight: warning: TEXT`` on stderr.
    ``verbose``/``log``: as :func:`configure` (default: what it set). An exception from the
    block propagates unchanged; the held-back lines are then in the capture's ``tail`` and
    in :func:`take_tail`.
    """
    warn = warn or _warn_once
    verbose = _settings["verbose"] if verbose is None else verbose
    log = _settings["log"] if log is None else log
    cap = Capture(keep)
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):     # no real stdout (an IDE, a test runner): nothing to sort
        yield cap
        return
    if _state["depth"] == 0:
        _recent.clear()
    _state["depth"] += 1                          # the outermost capture sorts what nested ones caught
    _flush_all()
    saved = os.dup(fd)
    try:
        with tempfile.TemporaryFile() as buf:
            os.dup2(buf.fileno(), fd)
            try:
                yield cap
            except BaseException:
                cap.failed = True
                raise
            finally:
                _flush_all()
                os.dup2(saved, fd)
                buf.seek(0)
                raw = buf.read()
                _sort(raw.decode("utf-8", "replace"), raw, cap, warn, verbose, log, fd)
    finally:
        os.close(saved)
        _state["depth"] -= 1


def take_tail():
    """The held-back lines before the last failed capture (oldest first), once: then ``[]``."""
    tail, _state["failed_tail"] = _state["failed_tail"], []
    return tail


def failure_lines(error_line, tail=None, width=200):
    """The lines to print for a failure: Blender's held-back ``tail`` (default :func:`take_tail`),
    under a heading (naming the log file, if any) and indented, each cut to ``width`` characters,
    then ``error_line`` last."""
    tail = take_tail() if tail is None else list(tail)
    if not tail:
        return [error_line]
    log = _settings["log"]
    where = f" (all of them in {names.shorten_path(log, 100)})" if isinstance(log, str) else ""
    head = f"qflight: Blender's last {len(tail)} log line{'s' if len(tail) != 1 else ''} before the error{where}:"
    return [head] + ["  " + names.shorten(line, width - 2) for line in tail] + [error_line]
