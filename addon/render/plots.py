"""Charts of the comparison: angular speed, horizon tilt (roll) and where the camera looks.

numpy only: each chart is a :class:`Canvas`; :mod:`addon.render.images` saves it as
PNG. Every chart marks the key frames, so a jump or a swing can be read against the
poses the animator set.
"""

import numpy as np

from .. import core
from .raster import Canvas

__all__ = ["COLORS", "speed_chart", "roll_chart", "horizon_tilt_deg", "mini_trace"]

# One colour per twin, the same in every picture, in the clip and in the report.
COLORS = {"EULER": (0.85, 0.20, 0.15, 1.0), "QUATERNION": (0.95, 0.60, 0.05, 1.0),
          "SLERP": (0.20, 0.45, 0.85, 1.0), "SQUAD": (0.15, 0.65, 0.30, 1.0),
          "SMOOTHED": (0.62, 0.32, 0.80, 1.0)}
_INK, _GRID, _KEY = (0.1, 0.1, 0.1, 1.0), (0.90, 0.90, 0.90, 1.0), (0.45, 0.45, 0.45, 1.0)
_WHITE = (1.0, 1.0, 1.0, 1.0)
KEY_TICK = (0.5, 0.5, 0.5, 1.0)   # key frames on the clip's speed traces
UNDEFINED_TILT_DEG = 5.0        # no horizon when the camera looks within this of straight up or down


def _nice_step(span, target=6):
    raw = span / target
    mag = 10 ** np.floor(np.log10(raw)) if raw > 0 else 1.0
    for m in (1, 2, 2.5, 5, 10):
        if m * mag >= raw:
            return m * mag
    return 10 * mag


def _legend(c, labels, x, y, scale):
    """Colour swatches and names, boxed, with the top-left corner at (x, y)."""
    w = max(c.text_size(t, scale)[0] for t in labels.values()) + 26 * scale
    h = len(labels) * 11 * scale + 4 * scale
    c.rect(x - 4 * scale, y - 3 * scale, x + w, y + h, _WHITE)
    c.polyline([x - 4 * scale, x + w, x + w, x - 4 * scale, x - 4 * scale],
               [y - 3 * scale, y - 3 * scale, y + h, y + h, y - 3 * scale], _GRID)
    for i, (kind, label) in enumerate(labels.items()):
        yy = y + i * 11 * scale
        c.rect(x, yy + 3 * scale, x + 16 * scale, yy + 6 * scale, COLORS.get(kind, _INK))
        c.text(x + 21 * scale, yy, label, _INK, scale)


def _legend_row(c, labels, x, y, scale):
    """Colour swatches and names in one row from (x, y)."""
    for kind, label in labels.items():
        c.rect(x, y + 3 * scale, x + 16 * scale, y + 6 * scale, COLORS.get(kind, _INK))
        c.text(x + 20 * scale, y, label, _INK, scale)
        x += 20 * scale + c.text_size(label, scale)[0] + 14 * scale


def _angle_step(span):
    """A tick step for degrees: 1, 2, 5, 10, 15, 30, 45, 90, 180 or 360."""
    for step in (1, 2, 5, 10, 15, 30, 45, 90, 180, 360):
        if span / step <= 8:
            return float(step)
    return _nice_step(span, 8)


class _Axes:
    """A frame-axis chart area: maps frames and values to pixels, draws grid and keys."""

    def __init__(self, c, t0, t1, v0, v1, scale, left=None):
        self.c, self.scale = c, scale
        self.left, self.right = left or 62 * scale, c.width - 14 * scale
        self.top, self.bottom = 42 * scale, c.height - 44 * scale
        self.t0, self.t1 = t0, (t1 if t1 > t0 else t0 + 1.0)
        self.v0, self.v1 = v0, (v1 if v1 > v0 else v0 + 1.0)

    def x(self, t):
        return self.left + (np.asarray(t, dtype=np.float64) - self.t0) / (self.t1 - self.t0) * (self.right - self.left)

    def y(self, v):
        return self.bottom - (np.asarray(v, dtype=np.float64) - self.v0) / (self.v1 - self.v0) * (self.bottom - self.top)

    def grid(self, unit, step=None):
        c, s = self.c, self.scale
        step = step or _nice_step(self.v1 - self.v0)
        for v in np.arange(np.ceil(self.v0 / step) * step, self.v1 + 1e-9, step):
            c.polyline([self.left, self.right], [self.y(v)] * 2, _INK if abs(v) < 1e-12 else _GRID)
            c.text(self.left - 5 * s, int(self.y(v)) - 4 * s, f"{v:g}{unit}", _INK, s, "right")
        tstep = max(_nice_step(self.t1 - self.t0), 1.0)
        for f in np.arange(np.ceil(self.t0 / tstep) * tstep, self.t1 + 1e-9, tstep):
            c.polyline([self.x(f)] * 2, [self.bottom, self.bottom + 4 * s], _INK)
            c.text(int(self.x(f)), self.bottom + 7 * s, f"{f:g}", _INK, s, "center")
        c.polyline([self.left, self.left, self.right], [self.top, self.bottom, self.bottom], _INK, 2)
        c.text(self.right, self.bottom + 17 * s, "Frame", _INK, s, "right")

    def keys(self, key_frames):
        """Dashed grey line at each key frame, labelled "key N" above the chart (skipping
        labels that would collide)."""
        c, s = self.c, self.scale
        last_right = -1e9
        for i, f in enumerate(key_frames):
            x = float(self.x(f))
            ys = np.arange(self.top, self.bottom, 6 * s)
            for y0 in ys:
                c.polyline([x, x], [y0, min(y0 + 3 * s, self.bottom)], _KEY)
            label = f"key {i + 1}"
            w = c.text_size(label, s)[0]
            lx = min(max(x - w / 2, self.left - 2 * s), c.width - w - 2 * s)      # inside the picture
            if lx > last_right + 4 * s:
                c.text(int(lx), self.top - 12 * s, label, _KEY, s)
                last_right = lx + w
            c.polygon([x - 3 * s, x + 3 * s, x], [self.top - 2 * s, self.top - 2 * s, self.top + 3 * s], _KEY)


def speed_chart(times, speeds, labels, key_frames=(), title="Angular speed: how fast the camera turns",
                width=960, height=480, scale=2):
    """Angular speed (°/frame) against frame for every twin, key frames marked.

    Parameters
    ----------
    times : array_like, shape (m,), the frame each speed belongs to (interval midpoints)
    speeds : dict kind -> array_like, shape (m,), °/frame
    labels : dict kind -> legend text
    key_frames : array_like, shape (K,)
    """
    c = Canvas(width, height)
    t = np.asarray(times, dtype=np.float64)
    vmax = max(float(np.max(v)) for v in speeds.values()) * 1.1 or 1.0
    ax = _Axes(c, float(t.min()), float(t.max()), 0.0, vmax, scale)
    ax.grid("°")
    ax.keys(key_frames)
    for kind, v in speeds.items():
        c.polyline(ax.x(t), ax.y(v), COLORS.get(kind, _INK), 2)
    c.text(14 * scale, 8 * scale, title, _INK, scale)
    c.text(14 * scale, 19 * scale, "degrees per frame; a spike or a step at a key is a jolt on screen",
           _KEY, scale)
    _legend_row(c, labels, ax.left, c.height - 13 * scale, scale)
    return c


def horizon_tilt_deg(quats, undefined_deg=UNDEFINED_TILT_DEG):
    """Horizon tilt (roll) of a camera, degrees: how far its picture's horizon is turned.

    The angle of the camera's right axis (local +X) out of the horizontal plane, signed
    so that positive turns the picture clockwise, 0 for a level camera, ±180° upside
    down; unwrapped along the flight, NaN where the camera looks within
    ``undefined_deg`` of straight up or down (no horizon there).

    Parameters
    ----------
    quats : array_like, shape (n, 4), camera orientations (w, x, y, z); a camera looks along −Z, up +Y

    Returns
    -------
    ndarray, shape (n,)
    """
    q = np.asarray(quats, dtype=np.float64)
    right, up, view = (core.rotate(q, v) for v in ([1.0, 0, 0], [0, 1.0, 0], [0, 0, -1.0]))
    tilt = np.arctan2(right[:, 2], up[:, 2])
    defined = np.abs(view[:, 2]) < np.cos(np.radians(undefined_deg))
    out = np.full(len(q), np.nan)
    # unwrap each defined run so a roll through 180° reads as one smooth turn
    edges = np.flatnonzero(np.diff(np.concatenate([[0], defined.astype(int), [0]])))
    for a, b in zip(edges[::2], edges[1::2]):
        out[a:b] = np.degrees(np.unwrap(tilt[a:b]))
    return out


def roll_chart(times, tilts, labels, key_frames=(), title="Horizon tilt (roll): is the picture level?",
               width=960, height=480, scale=2):
    """Horizon tilt (°) against frame for every twin, key frames marked.

    ``tilts``: dict kind -> (m,) degrees, NaN where there is no horizon (gaps).
    """
    c = Canvas(width, height)
    t = np.asarray(times, dtype=np.float64)
    finite = np.concatenate([np.asarray(v)[np.isfinite(v)] for v in tilts.values()] + [np.zeros(1)])
    lo, hi = float(finite.min()), float(finite.max())
    pad = max(0.08 * (hi - lo), 5.0)
    step = _angle_step(hi - lo + 2 * pad)
    ax = _Axes(c, float(t.min()), float(t.max()), np.floor((lo - pad) / step) * step,
               np.ceil((hi + pad) / step) * step, scale)
    ax.grid("°", step)
    ax.keys(key_frames)
    for kind, v in tilts.items():
        c.polyline(ax.x(t), ax.y(v), COLORS.get(kind, _INK), 2)
    c.text(14 * scale, 8 * scale, title, _INK, scale)
    c.text(14 * scale, 19 * scale, "0° level, +90° picture turned clockwise on its side; "
           "gaps: looking straight up or down", _KEY, scale)
    _legend_row(c, labels, ax.left, c.height - 13 * scale, scale)
    return c


def mini_trace(times, speed, width, height, vmax=None, color=(1, 1, 1, 1), background=(0, 0, 0, 0), keys=()):
    """A small speed trace for a clip caption: the curve, a grey tick at each key frame in
    range (``keys``), on ``background``.

    Returns the canvas and a function frame -> x pixel, so a cursor can follow it.
    """
    c = Canvas(width, height, background)
    t = np.asarray(times, dtype=np.float64)
    v = np.asarray(speed, dtype=np.float64)
    vmax = vmax or (float(v.max()) * 1.05 or 1.0)
    t0, t1 = float(t[0]), float(t[-1]) if t[-1] > t[0] else float(t[0]) + 1.0
    fx = lambda f: 1 + (np.asarray(f, dtype=np.float64) - t0) / (t1 - t0) * (width - 3)   # noqa: E731
    c.polyline([0, width - 1], [height - 1] * 2, (0.6, 0.6, 0.6, 1.0))
    for k in keys:
        if t0 <= k <= t1:
            c.polyline([fx(k)] * 2, [0, height - 1], KEY_TICK)
    c.polyline(fx(t), (height - 2) - v / vmax * (height - 4), color, 2 if height >= 16 else 1)
    return c, fx
