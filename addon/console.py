"""What Blender prints while the CLI runs an operator or saves a file (plain Python, no bpy).

In background mode Blender echoes every operator report on stdout (``Info: <verdict>``,
``Info: Saved copy as "<temporary name>"``, ``Warning: ...``, ``Error: ...``). The CLI
prints its own results, so :func:`blender_reports` captures stdout at the file
descriptor level (C ``printf`` included) around one call and sorts it: ``Info:`` echoes
are dropped (the CLI prints the result itself, once, with the final file names),
``Warning:`` lines go to stderr as ``qflight: warning: ...``, ``Error:`` lines are
dropped (the error comes back as the exception the CLI prints as its one line), and
every other line (Blender's own log) is passed on to stdout unchanged.
"""

import contextlib
import ctypes
import os
import sys
import tempfile

__all__ = ["blender_reports", "sort_lines"]

try:
    _LIBC = ctypes.CDLL(None)                  # the process's own C library (POSIX dlopen(NULL))
except (OSError, TypeError):                   # Windows has no such handle: Python's flush only
    _LIBC = None


def _flush_all():
    sys.stdout.flush()
    sys.stderr.flush()
    if _LIBC is not None:
        with contextlib.suppress(AttributeError, OSError):
            _LIBC.fflush(None)                 # C stdio buffers (Blender's printf)


def sort_lines(text):
    """``(stdout_lines, warnings)`` of captured Blender output, by the rules above."""
    out, warnings = [], []
    for line in text.splitlines():
        if line.startswith("Info: "):
            continue
        if line.startswith("Error: "):
            continue
        if line.startswith("Warning: "):
            warnings.append(line[len("Warning: "):])
            continue
        out.append(line)
    return out, warnings


@contextlib.contextmanager
def blender_reports(warn=None):
    """Capture stdout (fd 1) for the block, then print it sorted (see the module's doc).

    ``warn(text)`` prints a warning; default: ``qflight: warning: TEXT`` on stderr.
    """
    warn = warn or (lambda w: print(f"qflight: warning: {w}", file=sys.stderr, flush=True))
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):     # no real stdout (an IDE, a test runner): nothing to sort
        yield
        return
    _flush_all()
    saved = os.dup(fd)
    with tempfile.TemporaryFile() as buf:
        os.dup2(buf.fileno(), fd)
        try:
            yield
        finally:
            _flush_all()
            os.dup2(saved, fd)
            os.close(saved)
            buf.seek(0)
            lines, warnings = sort_lines(buf.read().decode("utf-8", "replace"))
            for line in lines:
                print(line)
            sys.stdout.flush()
            for w in warnings:
                warn(w)
