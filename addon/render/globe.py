"""The view-direction globe: each twin's view direction as a path on the unit sphere (numpy only)."""

import numpy as np

from .plots import _GRID, _INK, _KEY, _WHITE, COLORS, _legend
from .raster import Canvas

__all__ = ["trace_chart"]


def _key_indices(times, key_frames):
    t = np.asarray(times, dtype=np.float64)
    return [int(np.argmin(np.abs(t - f))) for f in key_frames]


def _box(c, x, y, text, scale):
    """(x0, y0, x1, y1) of ``text`` drawn with its top left at (x, y), with a one-pixel halo."""
    w, h = c.text_size(text, scale)
    return x - scale, y - scale, x + w + scale, y + h + scale


def _clear_spot(c, x, y, text, scale, taken):
    """Where a key's label goes beside its mark at (x, y): the first of four corners whose box
    overlaps no box in ``taken`` (else the least crowded one)."""
    w, _ = c.text_size(text, scale)
    spots = [(int(x) + 6 * scale, int(y) - 10 * scale), (int(x) + 6 * scale, int(y) + 4 * scale),
             (int(x) - 6 * scale - w, int(y) - 10 * scale), (int(x) - 6 * scale - w, int(y) + 4 * scale)]

    def overlap(spot):
        a = _box(c, *spot, text, scale)
        return sum(max(0, min(a[2], b[2]) - max(a[0], b[0])) * max(0, min(a[3], b[3]) - max(a[1], b[1]))
                   for b in taken)
    return min(spots, key=overlap)


def trace_chart(directions, labels, times=None, key_frames=(),
                title="Where the camera looks: its view direction on a globe", size=640, scale=2):
    """Each twin's view direction as a path on the unit sphere, seen from the front right
    and above (orthographic): world axes, the horizon, start, end, numbered key poses and
    arrows for the direction of travel. The far side of the globe is drawn faint.

    ``directions``: dict kind -> (n, 3) unit vectors sampled at ``times`` (n,).
    """
    c = Canvas(size, size + 30 * scale)
    cx, cy, rad = size / 2, size / 2 + 32 * scale, size * 0.38
    eye = np.array([1.0, -1.0, 0.8]) / np.linalg.norm([1.0, -1.0, 0.8])
    right = np.cross([0.0, 0.0, 1.0], eye)
    right /= np.linalg.norm(right)
    up = np.cross(eye, right)

    def px(p):
        p = np.asarray(p, dtype=np.float64)
        return cx + rad * (p @ right), cy - rad * (p @ up)

    ang = np.linspace(0, 2 * np.pi, 361)
    c.polyline(cx + rad * np.cos(ang), cy - rad * np.sin(ang), _INK, 2)           # the globe's rim
    for lat in np.radians([-60, -30, 0, 30, 60]):                                   # parallels, near half
        p = np.stack([np.cos(lat) * np.cos(ang), np.cos(lat) * np.sin(ang), np.full_like(ang, np.sin(lat))], 1)
        p[p @ eye < 0] = np.nan
        c.polyline(*px(p), _KEY if lat == 0 else _GRID, 2 if lat == 0 else 1)
    lon = np.radians(np.arange(0, 360, 15))
    cand = np.stack([np.cos(lon), np.sin(lon), np.zeros_like(lon)], 1)
    cand = cand[cand @ eye > 0.15]
    seen = np.concatenate([np.asarray(d, dtype=np.float64) for d in directions.values()])
    far = cand[np.argmax(np.min(np.linalg.norm(cand[:, None] - seen[None], axis=2), axis=1))]
    hx, hy = px(far)
    c.text(int(hx), int(hy) + 3 * scale, "horizon", _KEY, scale, "center", halo=_WHITE)
    taken = []                                   # label boxes drawn so far: key labels keep clear of them
    axis_labels = []                             # drawn last, over the paths and marks
    for axis, name in (((1, 0, 0), "+X"), ((0, 1, 0), "+Y"), ((0, 0, 1), "+Z up")):
        ex, ey = px(np.array(axis) * 1.18)
        c.polyline([cx, ex], [cy, ey], _KEY, 1)
        c.arrowhead(ex, ey, ex - cx, ey - cy, 5 * scale, _KEY)
        axis_labels.append((int(ex) + 4 * scale, int(ey) - 4 * scale, name))
        taken.append(_box(c, int(ex) + 4 * scale, int(ey) - 4 * scale, name, scale))
    for kind, d in directions.items():
        d = np.asarray(d, dtype=np.float64)
        front = d @ eye >= 0
        col = np.array(COLORS.get(kind, _INK))
        faint = tuple(0.35 * col[:3] + 0.65) + (1.0,)
        for mask, colour, w in ((~front, faint, 1), (front, tuple(col), 3)):
            c.polyline(*px(np.where(mask[:, None], d, np.nan)), colour, w)
        xs, ys = px(d)
        seg = np.hypot(np.diff(xs), np.diff(ys))
        along = np.concatenate([[0], np.cumsum(seg)])
        for s in np.linspace(0, along[-1], 7)[1:-1]:                 # direction of travel
            i = int(np.searchsorted(along, s))
            j = max(i - 2, 0)
            if i < len(xs) and along[i] > along[j]:
                c.arrowhead(xs[i], ys[i], xs[i] - xs[j], ys[i] - ys[j], 7 * scale,
                            tuple(col) if front[i] else faint)
    first = next(iter(directions.values()))
    d0 = np.asarray(first, dtype=np.float64)
    if times is not None and len(key_frames):
        for n, i in enumerate(_key_indices(times, key_frames)):
            if n == 0 or n == len(key_frames) - 1:
                continue                                     # start and end are marked below
            x, y = px(d0[i])
            c.disc(x, y, 4 * scale, _INK)
            c.disc(x, y, 2 * scale, _WHITE)
            lx, ly = _clear_spot(c, x, y, str(n + 1), scale, taken)
            c.text(lx, ly, str(n + 1), _INK, scale, halo=_WHITE)
            taken.append(_box(c, lx, ly, str(n + 1), scale))
    (sx, sy), (ex, ey) = px(d0[0]), px(d0[-1])
    n_keys = max(len(key_frames), 2)

    def tag(x, y, text):                       # beside the mark, on the side towards the middle
        right = x > cx
        c.text(int(x) + (-9 if right else 9) * scale, int(y) + 5 * scale, text, _INK, scale,
               "right" if right else "left", halo=_WHITE)
    c.disc(sx, sy, 6 * scale, _INK)
    tag(sx, sy, "Start (key 1)")
    c.rect(ex - 5 * scale, ey - 5 * scale, ex + 5 * scale, ey + 5 * scale, _INK)
    tag(ex, ey, f"End (key {n_keys})" if len(key_frames) else "End")
    for x, y, name in axis_labels:
        c.text(x, y, name, _INK, scale, halo=_WHITE)
    c.text(14 * scale, 8 * scale, title, _INK, scale)
    c.text(14 * scale, 19 * scale, "numbers: key poses; arrows: direction of travel", _KEY, scale)
    c.text(14 * scale, 30 * scale, "seen from front right, above; faint: far side", _KEY, scale)
    _legend(c, labels, 14 * scale, c.height - len(labels) * 11 * scale - 6 * scale, scale)
    return c
