"""Accepted ranges of every numeric setting, in one place (plain Python, no bpy).

Each :class:`Range` is the one definition of a concept: the Flight tab's properties
take their ``min``/``max`` from it (Blender's own fields clamp what is typed, as every
Blender field does), operators take it as soft limits and refuse out-of-range values
from scripts with a report (no silent clamping), and the CLI parses its options with
it and documents it in ``--help``. A value outside is refused with one line that
names the setting, the value and the accepted range.

A :class:`Setting` is one setting of an options value (``addon.operation_options``),
declared once as the metadata of its dataclass field: label, one-line doc, type, default,
range (a :class:`Range`: its limits, default and unit) or choices; the Flight tab's and
the operators' properties, the CLI's options and docs/settings.md are made from it.
"""

import math
import re

from .names import shorten

__all__ = ["Range", "Setting", "TOLERANCE", "BAKE_SUBFRAMES", "EASE", "LOCATION_TOLERANCE", "COMPARE_SUBFRAMES",
           "GIMBAL_MARGIN", "SMOOTH", "MEASURE_SAMPLES", "PANEL_SIZE", "FPS", "FRAME", "KEY_FRAME", "PANEL_NAMES",
           "check_values", "check_index", "fps_pair", "parse_frames", "parse_size", "parse_panels", "check_frame_range"]


_FLT_MAX = 3.4028234663852886e38     # Blender stores float properties as float32: it turns ±inf into ±FLT_MAX


def _limit(v):
    """A range limit, exactly: 1048574, not 1.04857e+06."""
    return str(int(v)) if float(v).is_integer() else _fmt(v)


def _given(text):
    """A word as the user typed it, quoted, cut in the middle when long (the message keeps its reason)."""
    return shorten(repr(text), 62)


def _fmt(v):
    if isinstance(v, float) and math.isfinite(v) and abs(v) >= _FLT_MAX:
        v = math.copysign(math.inf, v)
    return f"{v:g}" if isinstance(v, float) else str(v)


class Range:
    """An accepted closed range ``[lo, hi]`` of an int or float setting.

    Parameters
    ----------
    label : str, the name users read (property label)
    kind : int or float
    lo, hi : the limits, both accepted
    default : the default value
    unit : str, printed after the range ("degrees", "pixels", ...)
    even : bool, only even integers are accepted
    """

    def __init__(self, label, kind, lo, hi, default, unit="", even=False):
        self.label, self.kind, self.lo, self.hi = label, kind, kind(lo), kind(hi)
        self.default, self.unit, self.even = kind(default), unit, even

    @property
    def accepted(self):
        text = f"{'even numbers' if self.even else ('whole numbers' if self.kind is int else 'numbers')} " \
               f"from {_limit(self.lo)} to {_limit(self.hi)}"
        return f"{text} {self.unit}".rstrip()

    def check(self, value, name=None):
        """Return ``value`` as ``kind`` if accepted, else raise ``ValueError`` naming ``name``."""
        name = name or self.label
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{name} {_given(value)} is not a number; accepted: {self.accepted}")
        finite = isinstance(value, int) or math.isfinite(value)       # a huge int overflows isfinite
        if self.kind is int and (not finite or value != int(value)):
            raise ValueError(f"{name} {shorten(_fmt(value), 40)} is not a whole number; "
                             f"accepted: {self.accepted}")
        if not finite or not self.lo <= value <= self.hi:
            raise ValueError(f"{name} {shorten(_fmt(value), 40)} is out of range; accepted: {self.accepted}")
        value = self.kind(value)
        if self.even and value % 2:
            raise ValueError(f"{name} {value} is odd (H.264 needs even sizes); accepted: {self.accepted}")
        return value

    def parse(self, text, name=None):
        """Parse a command-line word and check it."""
        try:
            value = int(text) if self.kind is int else float(text)
        except (TypeError, ValueError):
            raise ValueError(f"{name or self.label} {_given(text)} is not a "
                             f"{'whole number' if self.kind is int else 'number'}; accepted: {self.accepted}") from None
        return self.check(value, name)

    def prop(self, **kw):
        """Keyword arguments for a PropertyGroup's ``bpy.props`` property: hard limits."""
        return dict(kw, min=self.lo, max=self.hi, soft_min=self.lo, soft_max=self.hi)

    def op_prop(self, **kw):
        """Keyword arguments for an operator property: soft limits only, :meth:`check` refuses."""
        return dict(kw, soft_min=self.lo, soft_max=self.hi)

    def help(self, text=""):
        return f"{text}; {self.accepted}" if text else self.accepted


class Setting:
    """One setting of an options value, declared once (the metadata of its dataclass field).

    Parameters
    ----------
    label : str, the name users read (the property's name)
    doc : str, one line: the property's description and the CLI's help
    range : Range, for a number: its kind, limits, default and unit
    choices : tuple of str, for a choice: the accepted identifiers, in the library's order
    items : tuple of (identifier, name, description), the menu of a choice, in menu order
    default : the default of a choice or an on/off setting (a number's is its range's)
    what : str, what a refusal calls it: "unknown method 'X': use one of ...", "Tolerance -1 is out of
        range; ..." (default: the label without a trailing " (°)")
    cli : str, the CLI option that sets it, if any
    ui : dict, how the Flight tab shows it (``precision``, ``subtype``)
    """

    def __init__(self, label, doc, range=None, choices=None, items=None, default=None, what=None, cli=None,
                 ui=None):
        self.label, self.doc, self.range, self.cli, self.ui = label, doc, range, cli, dict(ui or {})
        self.choices = tuple(choices) if choices is not None else None
        self.items = tuple(items) if items is not None else \
            (tuple((c, c, "") for c in self.choices) if self.choices else None)
        self.kind = range.kind if range else str if choices else bool
        self.default = range.default if range else default if choices else bool(default)
        self.what = what or self.name
        if self.choices is not None:
            assert {i[0] for i in self.items} == set(self.choices), f"{label}: menu out of step with its choices"
            assert self.default in self.choices, f"{label}: default {self.default!r} is not a choice"

    @property
    def name(self):
        """The label without a trailing " (°)" (the unit is said where the value is)."""
        return self.label.removesuffix(" (°)")

    @property
    def unit(self):
        return self.range.unit if self.range else ""

    @property
    def description(self):
        """The property's description: the doc, and for a number its range."""
        return self.range.help(self.doc) if self.range else self.doc

    def check(self, value):
        """Return ``value`` as the setting's type if accepted, else raise ``ValueError``."""
        if self.range is not None:
            return self.range.check(value, self.what)
        if self.choices is not None:
            if value not in self.choices:
                raise ValueError(f"unknown {self.what} {value!r}: use one of {', '.join(self.choices)}")
            return value
        return bool(value)

    def rna(self, operator=False):
        """``(bpy.props function name, keywords)`` of the setting's property: hard limits on a
        PropertyGroup, soft limits only on an operator (``operator=True``), whose execute refuses."""
        kw = dict(name=self.label, description=self.description, default=self.default, **self.ui)
        if self.range is not None:
            kw = self.range.op_prop(**kw) if operator else self.range.prop(**kw)
            return ("IntProperty" if self.kind is int else "FloatProperty"), kw
        if self.choices is not None:
            return "EnumProperty", dict(kw, items=self.items)
        return "BoolProperty", kw


# The bake's default: the fewest Bezier keys within 0.01° of the exact curve (0 keys every sample).
TOLERANCE = Range("Tolerance", float, 0.0, 10.0, 0.01, "degrees")
# Smoothing a recording: the largest departure from it (0 = off, the flight passes through every pose).
SMOOTH = Range("Smooth", float, 0.0, 10.0, 0.0, "degrees (0 = off)")
BAKE_SUBFRAMES = Range("Subframes", int, 1, 16, 1, "samples per frame")
EASE = Range("Ease", float, 0.0, 0.5, 0.0, "(fraction of the flight)")
LOCATION_TOLERANCE = Range("Location Tolerance", float, 0.0, 1000.0, 0.001, "scene units")
COMPARE_SUBFRAMES = Range("Samples per Frame", int, 1, 16, 4, "samples per frame")
GIMBAL_MARGIN = Range("Gimbal Margin", float, 0.1, 45.0, 5.0, "degrees")
MEASURE_SAMPLES = Range("Samples per Frame", int, 1, 64, 4, "samples per frame")
PANEL_SIZE = Range("Panel Size", int, 16, 4096, 480, "pixels", even=True)
FPS = Range("Frame Rate", float, 1.0, 240.0, 24.0, "frames per second")
# Blender's own frame limits (MINAFRAME, MAXFRAME); negative frames and 0 are ordinary frames.
FRAME = Range("Frame", int, -1048574, 1048574, 1, "")
KEY_FRAME = Range("Frame", float, -1048574, 1048574, 1, "(subframes allowed)")   # a key pose's time
PANEL_NAMES = ("euler", "quaternion", "slerp", "squad")

# Operator/property identifier -> its range (what check_values knows). The options values of
# addon.operation_options do not use it: each checks its fields against their own declarations.
_BY_NAME = {"tolerance_deg": TOLERANCE, "subframes": BAKE_SUBFRAMES, "ease_in": EASE, "ease_out": EASE,
            "location_tolerance": LOCATION_TOLERANCE,
            "smooth_deg": SMOOTH, "margin_deg": GIMBAL_MARGIN,
            "samples_per_frame": MEASURE_SAMPLES, "panel_width": PANEL_SIZE, "panel_height": PANEL_SIZE,
            "fps": FPS, "frame_start": FRAME, "frame_end": FRAME}


def check_values(values, ranges=None, labels=None):
    """Check each ``name: value`` of ``values`` against its range; return the checked dict.

    ``ranges`` overrides the range of some names (the Compare's ``subframes`` is
    :data:`COMPARE_SUBFRAMES`); ``labels`` the names printed. Names without a
    range pass through unchanged. Raises ``ValueError`` on the first refused value.
    """
    table = dict(_BY_NAME, **(ranges or {}))
    labels = labels or {}
    out = {}
    for name, value in values.items():
        r = table.get(name)
        out[name] = r.check(value, labels.get(name, r.label if r is not EASE else name.replace("_", " ").title())) \
            if r is not None else value
    return out


def check_index(value, count, name="Index", what="key pose"):
    """A list index from an operator: -1 (the active item) or 0 to ``count - 1``; returns it."""
    if isinstance(value, bool) or not isinstance(value, int) or not (value == -1 or 0 <= value < count):
        accepted = f"-1 (the active {what}) or whole numbers from 0 to {count - 1}" if count else \
            f"none: the list has no {what}s yet"
        raise ValueError(f"{name} {value!r} is out of range; accepted: {accepted}")
    return value


def fps_pair(fps):
    """Blender's ``(fps, fps_base)`` for a frame rate: 24 -> (24, 1.0), 29.97 -> (30, 1.001001...)."""
    fps = FPS.check(fps)
    whole = math.ceil(fps)
    return whole, (1.0 if whole == fps else whole / fps)


def check_frame_range(first, last, name="frames"):
    """``(first, last)`` checked against :data:`FRAME`, with ``first <= last``."""
    first, last = FRAME.check(first, f"{name} start"), FRAME.check(last, f"{name} end")
    if last < first:
        raise ValueError(f"{name} {first}..{last} is empty: the end comes before the start")
    return first, last


_FRAMES_RE = re.compile(r"^\s*([+-]?\d+)\s*\.\.\s*([+-]?\d+)\s*$")
_OLD_FRAMES_RE = re.compile(r"^\s*(\d+)\s*-\s*(\d+)\s*$")


def parse_frames(text, name="--frames"):
    """``'A..B'`` (negative frames and 0 allowed, e.g. ``-20..10``) or ``'A-B'`` for A, B >= 0."""
    m = _FRAMES_RE.match(text) or _OLD_FRAMES_RE.match(text)
    if not m:
        raise ValueError(f"{name} {_given(text)} is not a frame range; accepted: START..END, "
                         f"e.g. 1..50 or -20..10, frames from {FRAME.lo} to {FRAME.hi}")
    return check_frame_range(int(m.group(1)), int(m.group(2)), name)


def parse_size(text, name="--panel-size"):
    """``'WxH'`` with both in :data:`PANEL_SIZE`."""
    m = re.match(r"^\s*(\d+)\s*[xX×]\s*(\d+)\s*$", text)
    if not m:
        raise ValueError(f"{name} {_given(text)} is not a size; accepted: WIDTHxHEIGHT, e.g. 480x270, "
                         f"{PANEL_SIZE.accepted}")
    return tuple(PANEL_SIZE.check(int(v), f"{name} {shorten(text, 40)}: {part}")
                 for part, v in zip(("width", "height"), m.groups()))


def parse_panels(text, name="--panels"):
    """A comma list of 2 to 4 distinct names of :data:`PANEL_NAMES`; returns their upper-case ids."""
    names = [p.strip().lower() for p in text.split(",")]
    unknown = [p for p in names if p not in PANEL_NAMES]
    if unknown or len(set(names)) != len(names) or not 2 <= len(names) <= 4:
        why = (f"unknown panel {_given(unknown[0])}" if unknown else
               "a panel is named twice" if len(set(names)) != len(names) else f"{len(names)} panel(s)")
        raise ValueError(f"{name} {_given(text)}: {why}; accepted: 2 to 4 of {','.join(PANEL_NAMES)}")
    return {p.upper() for p in names}
