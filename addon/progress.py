"""Progress of long work, one line on stderr (plain Python, no bpy).

::

    qflight: [3/17] rendering SQUAD frames 26-50 · 75/388 frames · 0:12 elapsed, ~0:50 left

On a terminal (``stream.isatty()``) this is ONE line, redrawn in place (carriage return,
padded with spaces over the previous text, cut to the terminal's width) and ended with a
newline by :meth:`Progress.finish`. Anywhere else (a log, a pipe, a CI job) it is one plain
line per step, never one per frame. The time left is estimated from the work done so far:
the units (frames) when a total is known, else the steps; there is no estimate before the
first unit (or step) is done, and no time at all in the first second.

A library needs no terminal knowledge: it takes a ``progress`` argument and calls
``p = progress.of(progress)`` then ``p.step(message, units)``, ``p.advance(units)``,
``p.finish(message)``; :func:`of` turns ``None`` into a silent reporter and a plain
``callback(done, total, message)`` into the same three methods. A :class:`Progress` is
itself such a callback (``progress(done, total, message)``, as ``clip.render_steps``
yields), a one-argument ``step(message)`` callable, and a context manager.

Other output on the same terminal (Blender's lines, warnings) must call
:func:`clear_line` first, so that it does not land in the middle of the progress line;
``addon.console`` does.
"""

import os
import shutil
import sys
import time

__all__ = ["Progress", "of", "clear_line", "clock"]

_LIVE = []                 # the Progress whose line is drawn on a terminal right now (0 or 1)


def clear_line():
    """Erase the progress line drawn on a terminal, if any; the next update draws it again."""
    for p in list(_LIVE):
        p.clear()


def clock(seconds):
    """``0:05``, ``12:34``, ``1:02:03``: a duration as a person reads it."""
    s = max(0, int(round(seconds)))
    h, m, s = s // 3600, s // 60 % 60, s % 60
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """A step counter with units (frames) done, elapsed and estimated remaining time.

    ``total_steps``: the number of steps (0: unknown). ``weights``: the units of each step
    instead (``total_steps = len(weights)``, ``total_units = sum(weights)``, and step ``i``
    counts ``weights[i]`` units unless ``step`` names others). ``total_units``/``unit``: the
    work in units and their name, shown as ``75/388 frames``. ``stream``: where to write
    (default: ``sys.stderr`` at each write). ``tty``: one updating line (True) or a line per
    step (False); default ``stream.isatty()``. ``width``: the terminal's columns (default:
    asked from the terminal). ``timer``: seconds, for tests (default ``time.monotonic``).
    """

    def __init__(self, total_steps=0, *, weights=None, total_units=None, unit="frames", stream=None, tty=None,
                 prefix="qflight: ", width=None, timer=time.monotonic, interval=0.1):
        self.weights = list(weights) if weights is not None else None
        self.total_steps = len(self.weights) if self.weights is not None else int(total_steps or 0)
        self.total_units = sum(self.weights) if self.weights is not None and total_units is None else total_units
        self.unit, self.prefix, self.interval = unit, prefix, interval
        self._stream, self._tty, self._width, self._timer = stream, tty, width, timer
        self.started = timer()
        self.steps_done = 0          # steps completed
        self.units_done = 0
        self.message = None          # the step under way (None before the first)
        self.finished = False
        self._step_end = 0           # units_done once the current step is complete
        self._drawn = 0              # characters of the line on the terminal now
        self._last_draw = None

    # -- the three calls a library makes ---------------------------------------------------
    def step(self, message, units=None, done=None):
        """Start the next step (the one before counts as complete): ``message``, of ``units`` units.

        ``done``: the number of steps completed before this one, when the caller counts them."""
        self._complete_step()
        if done is not None:
            self.steps_done = int(done)
        if units is None:
            w = self.weights
            units = w[self.steps_done] if w is not None and 0 <= self.steps_done < len(w) else 0
        self.message = " ".join(str(message).split())          # one line, whatever was passed
        self._step_end = self.units_done + units
        self._show(force=True)

    def advance(self, units=1):
        """``units`` more units of the current step are done (a frame rendered)."""
        self.units_done += units
        if self._is_tty():
            self._show(force=False)                            # a line per step elsewhere, never per frame

    def finish(self, message=None):
        """All done: the last line (with ``message``, e.g. ``wrote x.mp4``) and, on a terminal, a newline."""
        if self.finished:
            return
        self._complete_step()
        self.steps_done = max(self.steps_done, self.total_steps)
        self.units_done = max(self.units_done, self.total_units or 0)
        self.message = " ".join(str(message).split()) if message is not None else "done"
        self._show(force=True, final=True)
        self._end_line()
        self.finished = True

    # -- other ways to call it --------------------------------------------------------------
    def __call__(self, done, total=None, message="", units=None):
        """The callback form: ``done`` steps of ``total`` are complete, ``message`` starts now;
        ``done == total`` finishes with ``message``."""
        if total:
            self.total_steps = int(total)
        if self.total_steps and done >= self.total_steps:
            self.finish(message or None)
        else:
            self.step(message, units, done=done)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            self.finish()
        else:                                   # leave the last state readable above the error
            self._end_line()
            self.finished = True
        return False

    def clear(self):
        """Erase this line from the terminal (before other output); the next update redraws it."""
        if self._drawn:
            self._write("\r" + " " * self._drawn + "\r")
            self._drawn = 0
        if self in _LIVE:
            _LIVE.remove(self)

    # -- what is shown ----------------------------------------------------------------------
    def line(self, final=False):
        """The text of the progress line now (without the carriage return or newline)."""
        total = self.total_steps
        n = self.steps_done if final else min(self.steps_done + 1, total) if total else self.steps_done + 1
        text = f"{self.prefix}[{n}/{total}] {self.message}" if total else f"{self.prefix}[{n}] {self.message}"
        if self.total_units:
            text += f" · {min(self.units_done, self.total_units)}/{self.total_units} {self.unit}"
        elif self.units_done:
            text += f" · {self.units_done} {self.unit}"
        fraction, elapsed = self._fraction(), self._timer() - self.started
        if fraction > 0 and elapsed >= 1:                      # under a second: no time worth showing
            text += f" · {clock(elapsed)} elapsed"
            if not final and fraction < 1:
                text += f", ~{clock(elapsed * (1 - fraction) / fraction)} left"
        return text

    def _fraction(self):
        if self.total_units:
            return min(1.0, self.units_done / self.total_units)
        if self.total_steps:
            return min(1.0, self.steps_done / self.total_steps)
        return 0.0

    def _complete_step(self):
        if self.message is not None and not self.finished:
            self.units_done = max(self.units_done, self._step_end)
            self.steps_done += 1

    # -- writing -----------------------------------------------------------------------------
    def _stream_now(self):
        return self._stream if self._stream is not None else sys.stderr

    def _is_tty(self):
        if self._tty is not None:
            return self._tty
        try:
            return bool(self._stream_now().isatty())
        except (AttributeError, ValueError, OSError):     # a closed or fake stream
            return False

    def _columns(self):
        if self._width:
            return self._width
        try:
            return os.get_terminal_size(self._stream_now().fileno()).columns
        except (AttributeError, ValueError, OSError):
            return shutil.get_terminal_size((80, 24)).columns

    def _show(self, force, final=False):
        if self.finished or self.message is None:          # nothing to say before the first step
            return
        if not self._is_tty():
            self._write(self.line(final) + "\n")
            return
        now = self._timer()
        if not force and self._last_draw is not None and now - self._last_draw < self.interval:
            return
        self._last_draw = now
        text = self.line(final)
        room = max(10, self._columns() - 1)                   # a wrapped line cannot be redrawn
        if len(text) > room:
            text = text[:room - 1] + "…"
        self._write("\r" + text + " " * max(0, self._drawn - len(text)))
        self._drawn = len(text)
        for other in [p for p in _LIVE if p is not self]:
            _LIVE.remove(other)
        if self not in _LIVE:
            _LIVE.append(self)

    def _end_line(self):
        if self._drawn:
            self._write("\n")
            self._drawn = 0
        if self in _LIVE:
            _LIVE.remove(self)

    def _write(self, text):
        stream = self._stream_now()
        stream.write(text)
        stream.flush()


class _Silent:
    """What :func:`of` gives for ``None``: every call does nothing."""

    def step(self, message, units=None, done=None):
        pass

    def advance(self, units=1):
        pass

    def finish(self, message=None):
        pass


class _Calls:
    """What :func:`of` gives for a plain ``callback(done, total, message)``."""

    def __init__(self, callback, total_steps):
        self.callback, self.total_steps, self.done, self.started = callback, total_steps, 0, False

    def step(self, message, units=None, done=None):
        if done is not None:
            self.done = done
        elif self.started:
            self.done += 1
        self.started = True
        self.callback(self.done, self.total_steps, message)

    def advance(self, units=1):
        pass                                   # a plain callback hears of steps only

    def finish(self, message=None):
        self.callback(self.total_steps, self.total_steps, message if message is not None else "done")


def of(progress, total_steps=0):
    """``progress`` as an object with ``step``/``advance``/``finish``, for a library to call.

    ``None``: silent. A :class:`Progress`: itself (its step count set to ``total_steps`` if
    given). Any other callable: called as ``progress(done, total_steps, message)``.
    """
    if progress is None:
        return _Silent()
    if isinstance(progress, Progress):
        if total_steps:
            progress.total_steps = total_steps
        return progress
    if not callable(progress):
        raise TypeError(f"progress {progress!r}: is not callable; accepted: None, a Progress or "
                        "a function (done, total, message)")
    return _Calls(progress, total_steps)
