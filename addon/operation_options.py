"""The options object of each operation (plain Python, no bpy): built once by an operator or the
CLI, validated once where it is built against :mod:`addon.options`, passed to the library.

As ``bpy_extras.anim_utils.BakeOptions`` is built by ``NLA_OT_bake``: :class:`BakeOptions`
(``qflight.bake``, CLI ``bake``), :class:`CompareOptions` (``qflight.compare``, CLI
``compare``) and :class:`ReportOptions` (CLI ``report`` and ``demo``). The clip's is
``addon.blender.output.clip.ClipRequest`` (built by ``clip_request``, which checks every
number here too).
"""

from dataclasses import dataclass, fields

from . import core, options
from .core.paths import LOCATION_INTERPOLATIONS
from .core.timing import TIMINGS

__all__ = ["BakeOptions", "CompareOptions", "ReportOptions", "MAX_SAMPLES"]

# Above this many samples a bake is refused (a million frames would need ~0.6 GB of
# keyframes and many seconds); the limit is the reason given to the user.
MAX_SAMPLES = 1_000_000


def _choice(value, accepted, what):
    if value not in accepted:
        raise ValueError(f"unknown {what} {value!r}: use one of {', '.join(accepted)}")
    return value


@dataclass
class BakeOptions:
    """What a bake does; defaults as a target's Flight settings (``qflight``)."""

    method: str = "SQUAD"
    timing: str = "KEYED"
    tolerance_deg: float = options.TOLERANCE.default
    subframes: int = 1
    location_interpolation: str = "SMOOTH"
    ease_in: float = 0.0
    ease_out: float = 0.0
    location_tolerance: float = 0.001
    clamp: bool = False
    smooth_deg: float = options.SMOOTH.default

    def __post_init__(self):
        _choice(self.method, tuple(core.METHODS), "method")
        _choice(self.timing, TIMINGS, "timing")
        _choice(self.location_interpolation, LOCATION_INTERPOLATIONS, "location interpolation")
        checked = options.check_values({"tolerance_deg": self.tolerance_deg, "subframes": self.subframes,
                                        "ease_in": self.ease_in, "ease_out": self.ease_out,
                                        "location_tolerance": self.location_tolerance})
        self.tolerance_deg, self.location_tolerance = float(checked["tolerance_deg"]), \
            float(checked["location_tolerance"])
        self.subframes = int(checked["subframes"])
        self.ease_in, self.ease_out = float(checked["ease_in"]), float(checked["ease_out"])
        self.clamp = bool(self.clamp)
        self.smooth_deg = float(options.check_values({"smooth_deg": self.smooth_deg})["smooth_deg"])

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

    euler_order: str = "XYZ"
    location_interpolation: str = "SMOOTH"
    subframes: int = 4
    margin_deg: float = 5.0
    euler_filter: bool = False

    def __post_init__(self):
        _choice(self.euler_order, core.ORDERS, "Euler order")
        _choice(self.location_interpolation, LOCATION_INTERPOLATIONS, "location interpolation")
        checked = options.check_values({"subframes": self.subframes, "margin_deg": self.margin_deg},
                                       ranges={"subframes": options.COMPARE_SUBFRAMES})
        self.subframes, self.margin_deg = int(checked["subframes"]), float(checked["margin_deg"])
        self.euler_filter = bool(self.euler_filter)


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
