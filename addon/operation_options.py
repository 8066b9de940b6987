"""The options object of each operation (plain Python, no bpy): built once by an operator or the
CLI, validated once where it is built, passed to the library.

As ``bpy_extras.anim_utils.BakeOptions`` is built by ``NLA_OT_bake``: :class:`BakeOptions`
(``qflight.bake``, CLI ``bake``), :class:`CompareOptions` (``qflight.compare``, CLI
``compare``) and :class:`ReportOptions` (CLI ``report`` and ``demo``). The clip's is
``addon.blender.output.clip.ClipRequest`` (built by ``clip_request``, which checks every
number here too).

Each field of :class:`BakeOptions` and :class:`CompareOptions` is a setting declared once, in
its field's metadata (an :class:`addon.options.Setting`: label, one-line doc, type, default,
range or choices, unit, CLI option). ``__post_init__`` checks every field against it; the
Flight tab's and the operators' properties (``addon.ui.properties``), the CLI's options
(``addon.cli.arguments``) and docs/settings.md (``tools/settings_table.py``) are made from it.
"""

from dataclasses import dataclass, field, fields

from . import core, options
from .core.paths import LOCATION_INTERPOLATIONS
from .core.timing import TIMINGS
from .options import Setting

__all__ = ["BakeOptions", "CompareOptions", "ReportOptions", "MAX_SAMPLES", "settings"]

# Above this many samples a bake is refused (a million frames would need ~0.6 GB of
# keyframes and many seconds); the limit is the reason given to the user.
MAX_SAMPLES = 1_000_000


def _declared(setting):
    """A dataclass field whose default and metadata are the setting's one declaration."""
    return field(default=setting.default, metadata={"setting": setting})


def settings(options_type):
    """``{field name: Setting}`` of an options class (or value), in field order."""
    return {f.name: f.metadata["setting"] for f in fields(options_type) if "setting" in f.metadata}


def _check_settings(value):
    """Check every declared field of ``value`` once, in field order; keep each as its setting's type."""
    for name, setting in settings(value).items():
        setattr(value, name, setting.check(getattr(value, name)))


# The location's interpolation is one setting of both the bake and Compare (the twins move as the flight).
_LOCATION = Setting(
    "Location", "How the location moves between key poses", choices=LOCATION_INTERPOLATIONS,
    items=(("SMOOTH", "Smooth", "C1 spline through the key locations, on the same timing"),
           ("LINEAR", "Linear", "Straight lines between key locations")),
    default="SMOOTH", what="location interpolation")


@dataclass
class BakeOptions:
    """What a bake does; defaults as a target's Flight settings (``qflight``)."""

    method: str = _declared(Setting(
        "Method", "How the orientation is interpolated between key poses", choices=core.METHODS,
        items=(("SQUAD", "SQUAD", "Smooth spherical cubic through the key poses: even angular speed, "
                "no jumps at the keys"),
               ("SLERP", "SLERP", "Great-circle arcs at constant speed between key poses; "
                "the speed changes abruptly at each key")),
        default="SQUAD", what="method", cli="--method"))
    timing: str = _declared(Setting(
        "Timing", "When the flight passes each key pose", choices=TIMINGS,
        items=(("KEYED", "Keyed", "Reach each key pose at its own frame"),
               ("CONSTANT_SPEED", "Constant Speed", "Re-time the whole flight to turn at one steady angular "
                "speed over the same duration (key poses are passed at other frames)")),
        default="KEYED", what="timing", cli="--timing"))
    tolerance_deg: float = _declared(Setting(
        "Tolerance (°)", "0 keys every sample; above 0, write the fewest keys that keep Blender's own "
        "evaluation within this angle of the exact curve", options.TOLERANCE, cli="--tolerance",
        ui={"precision": 3}))
    subframes: int = _declared(Setting(
        "Subframes", "Samples per frame (more than 1 for motion blur)", options.BAKE_SUBFRAMES,
        cli="--subframes"))
    location_interpolation: str = _declared(_LOCATION)
    ease_in: float = _declared(Setting(
        "Ease In", "Fraction of the flight spent speeding up (Constant Speed)", options.EASE,
        ui={"subtype": "FACTOR"}))
    ease_out: float = _declared(Setting(
        "Ease Out", "Fraction of the flight spent slowing down (Constant Speed)", options.EASE,
        ui={"subtype": "FACTOR"}))
    location_tolerance: float = _declared(Setting(
        "Location Tolerance", "With Tolerance above 0: largest position error of the sparse location keys",
        options.LOCATION_TOLERANCE, ui={"precision": 4, "subtype": "DISTANCE"}))
    clamp: bool = _declared(Setting(
        "Clamp Overshoot", "SQUAD: limit the turn at each key pose so the camera never swings past a pose "
        "and back (as Auto Clamped handles against Auto); off is Shoemake's SQUAD", default=False))
    smooth_deg: float = _declared(Setting(
        "Smooth (°)", "For a recorded camera (a key pose on every frame, with jitter): bake a smooth curve "
        "that stays within this many degrees of the recording at every frame, as few keys, instead of "
        "passing through every pose (location within Location Tolerance); 0 is off", options.SMOOTH,
        cli="--smooth", ui={"precision": 2}))

    def __post_init__(self):
        _check_settings(self)

    @classmethod
    def names(cls):
        return tuple(f.name for f in fields(cls))

    @classmethod
    def from_settings(cls, settings, **overrides):
        """The options a target's Flight settings hold, with ``overrides``."""
        kw = {n: getattr(settings, n) for n in cls.names()}
        kw.update(overrides)
        return cls(**kw)


@dataclass
class CompareOptions:
    """What Compare builds and measures."""

    euler_order: str = _declared(Setting(
        "Euler Order", "Rotation order of the Euler twin (Compare from the Flight tab starts from the "
        "object's own)", choices=core.ORDERS, items=tuple((o, o, f"Euler order {o}") for o in core.ORDERS),
        default="XYZ", what="Euler order", cli="--euler-order"))
    location_interpolation: str = _declared(_LOCATION)
    subframes: int = _declared(Setting(
        "Samples per Frame", "Samples per frame of the measurements", options.COMPARE_SUBFRAMES))
    margin_deg: float = _declared(Setting(
        "Gimbal Margin (°)", "Euler middle angle this close to ±90° counts as gimbal lock", options.GIMBAL_MARGIN))
    euler_filter: bool = _declared(Setting(
        "Euler Filter", "Run Blender's Discontinuity (Euler) Filter on the Euler twin, as an animator might",
        default=False, cli="--euler-filter"))

    def __post_init__(self):
        _check_settings(self)


@dataclass
class ReportOptions:
    """What the HTML report shows: its folder, the clip to embed, the scene frames the clip shows."""

    folder: str
    clip: str = None
    clip_frames: tuple = None

    def __post_init__(self):
        if not self.folder or not str(self.folder).strip():
            raise ValueError("the report folder: an empty path is no folder name")
        if self.clip_frames is not None:
            self.clip_frames = options.check_frame_range(*self.clip_frames, "the clip's frames")
