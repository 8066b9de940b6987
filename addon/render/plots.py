"""Charts of the comparison: angular speed against frame, and the view-direction trace.

numpy only: each chart is a :class:`Canvas`; ``addon.blender.images`` saves it as PNG.
"""

import numpy as np

from .raster import Canvas

__all__ = ["COLORS", "speed_chart", "trace_chart"]

# One colour per twin, the same in every picture and in the clip labels.
COLORS = {"EULER": (0.85, 0.20, 0.15, 1.0), "QUATERNION": (0.95, 0.60, 0.05, 1.0),
          "SLERP": (0.20, 0.45, 0.85, 1.0), "SQUAD": (0.15, 0.65, 0.30, 1.0)}
_INK, _GRID = (0.1, 0.1, 0.1, 1.0), (0.88, 0.88, 0.88, 1.0)


def _nice_step(span, target=6):
    raw = span / target
    mag = 10 ** np.floor(np.log10(raw)) if raw > 0 else 1.0
    for m in (1, 2, 2.5, 5, 10):
        if m * mag >= raw:
            return m * mag
    return 10 * mag


def _legend(c, labels, x, y, scale):
    for i, (kind, label) in enumerate(labels.items()):
        yy = y + i * 10 * scale
        c.rect(x, yy + 2 * scale, x + 14 * scale, yy + 5 * scale, COLORS.get(kind, _INK))
        c.text(x + 18 * scale, yy, label, _INK, scale)


def speed_chart(times, speeds, labels, title="ANGULAR SPEED", width=960, height=480, scale=2):
    """Angular speed (°/frame) against frame for every twin on one chart.

    Parameters
    ----------
    times : (m,) interval start times; speeds : dict kind -> (m,) °/frame
    labels : dict kind -> legend text
    """
    c = Canvas(width, height)
    left, right, top, bottom = 70 * scale // 2, width - 20, 30 * scale // 2 + 10, height - 40 * scale // 2
    t = np.asarray(times, dtype=np.float64)
    vmax = max(float(np.max(v)) for v in speeds.values()) * 1.08 or 1.0
    t0, t1 = float(t.min()), float(t.max()) if t.max() > t.min() else float(t.min()) + 1
    sx = lambda v: left + (v - t0) / (t1 - t0) * (right - left)       # noqa: E731
    sy = lambda v: bottom - v / vmax * (bottom - top)                 # noqa: E731
    step = _nice_step(vmax)
    for v in np.arange(0, vmax, step):
        c.polyline([left, right], [sy(v)] * 2, _GRID)
        c.text(left - 6, int(sy(v)) - 3 * scale, f"{v:g}", _INK, scale, "right")
    tstep = _nice_step(t1 - t0)
    for f in np.arange(np.ceil(t0 / tstep) * tstep, t1 + 1e-9, tstep):
        c.polyline([sx(f)] * 2, [top, bottom], _GRID)
        c.text(int(sx(f)), bottom + 6, f"{f:g}", _INK, scale, "center")
    c.polyline([left, left, right], [top, bottom, bottom], _INK, 2)
    for kind, v in speeds.items():
        c.polyline(sx(t), sy(np.asarray(v)), COLORS.get(kind, _INK), 2)
    c.text(width // 2, 6, title, _INK, scale, "center")
    c.text(width // 2, height - 9 * scale, "FRAME", _INK, scale, "center")
    c.text(4, top - 9 * scale, "DEG/FRAME", _INK, scale)
    _legend(c, labels, right - 150 * scale // 2 - 60, top + 8, scale)
    return c


def trace_chart(directions, labels, title="VIEW DIRECTION ON THE UNIT SPHERE", size=640, scale=2):
    """Each twin's view direction as a path on the unit sphere (orthographic, from +X+Y+Z).

    ``directions`` : dict kind -> (n, 3) unit vectors.
    """
    c = Canvas(size, size)
    cx = cy = size // 2
    rad = size * 0.40
    eye = np.array([1.0, -1.0, 0.8]) / np.linalg.norm([1.0, -1.0, 0.8])   # looking from the front right
    right = np.cross([0.0, 0.0, 1.0], eye)
    right /= np.linalg.norm(right)
    up = np.cross(eye, right)
    ang = np.linspace(0, 2 * np.pi, 361)
    c.polyline(cx + rad * np.cos(ang), cy - rad * np.sin(ang), _INK, 2)           # the sphere's rim
    for lat in np.radians([-60, -30, 0, 30, 60]):                                   # parallels, front half
        p = np.stack([np.cos(lat) * np.cos(ang), np.cos(lat) * np.sin(ang), np.full_like(ang, np.sin(lat))], 1)
        front = p @ eye >= 0
        pts = np.where(front[:, None], p, np.nan)
        c.polyline(cx + rad * (pts @ right), cy - rad * (pts @ up), _GRID)
    for kind, d in directions.items():
        d = np.asarray(d, dtype=np.float64)
        front = d @ eye >= 0
        col = np.array(COLORS.get(kind, _INK))
        faint = tuple(0.35 * col[:3] + 0.65) + (1.0,)
        for mask, colour, w in ((~front, faint, 1), (front, tuple(col), 3)):
            pts = np.where(mask[:, None], d, np.nan)
            c.polyline(cx + rad * (pts @ right), cy - rad * (pts @ up), colour, w)
    c.text(size // 2, 6, title, _INK, scale, "center")
    c.text(size // 2, size - 9 * scale, "FAINT: BEHIND THE SPHERE", _INK, scale, "center")
    _legend(c, labels, 10, 30, scale)
    return c
