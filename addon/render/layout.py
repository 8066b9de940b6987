"""Where everything sits in a comparison clip, and its static background (numpy only).

A clip frame, top to bottom: the title band (title on the left, frame number and
timecode on the right), then for each row of panels the pictures side by side, each
with its caption band beneath (the twin's colour and name; with the live speed, a
small speed trace with a moving cursor and the speed in °/frame). Panels, bands and
the edge are parted by separator lines, so no label ever covers a picture.

Pixel rectangles are ``(x0, y0, x1, y1)``, row 0 at the top, x1 and y1 exclusive.
All sizes are even, as H.264 needs.
"""

import numpy as np

from .plots import COLORS, mini_trace
from .raster import Canvas

__all__ = ["Layout", "SEPARATOR", "BAND", "SEP"]

SEP = 4                                   # separator width, pixels
SEPARATOR = (0.55, 0.55, 0.55, 1.0)       # separator lines
BAND = (0.07, 0.07, 0.07, 1.0)            # title and caption bands
TRACE = (0.85, 0.85, 0.85, 1.0)


def _even(v):
    return int(2 * round(v / 2))


def grid(n):
    """(columns, rows) for n panels: 2 side by side, 3-4 as 2×2, 5-6 as 3×2 (a slot left
    empty is plain background)."""
    return (n, 1) if n <= 2 else (2, 2) if n <= 4 else (3, (n + 2) // 3)


class Layout:
    """Geometry of a clip of ``n`` panels of ``pw`` × ``ph`` pixels.

    Attributes: ``width``, ``height``, ``line`` (the height of one caption line),
    ``title_h``, ``caption_h`` and ``font`` (text size in pixels).
    """

    def __init__(self, n, pw, ph, show_speed=False):
        self.n, self.pw, self.ph, self.show_speed = n, pw, ph, show_speed
        self.cols, self.rows = grid(n)
        self.line = _even(max(14, min(pw // 16, ph // 9, 32)))
        self.font = max(9, int(self.line * 0.72))
        self.title_h = _even(max(self.line * 1.4, 24))
        self.caption_h = self.line * (2 if show_speed else 1) + 4
        self.width = SEP + self.cols * (pw + SEP)
        self.height = self.title_h + SEP + self.rows * (ph + self.caption_h + SEP)

    def picture(self, i):
        col, row = i % self.cols, i // self.cols
        x0 = SEP + col * (self.pw + SEP)
        y0 = self.title_h + SEP + row * (self.ph + self.caption_h + SEP)
        return x0, y0, x0 + self.pw, y0 + self.ph

    def caption(self, i):
        x0, _, x1, y1 = self.picture(i)
        return x0, y1, x1, y1 + self.caption_h

    def label_line(self, i):
        x0, y0, x1, _ = self.caption(i)
        return x0, y0 + 2, x1, y0 + 2 + self.line

    def speed_line(self, i):
        """The caption's second line: the speed trace on the left, the readout on the right."""
        x0, y0, x1, _ = self.caption(i)
        return x0, y0 + 2 + self.line, x1, y0 + 2 + 2 * self.line

    def trace(self, i):
        x0, y0, x1, y1 = self.speed_line(i)
        return x0 + self.line // 2, y0 + 2, x0 + int(0.58 * self.pw), y1 - 2

    def separators(self):
        """Rectangles of the separator lines (the background that shows between bands)."""
        out = [(0, self.title_h, self.width, self.title_h + SEP)]
        for r in range(self.rows):
            y1 = self.title_h + SEP + (r + 1) * (self.ph + self.caption_h + SEP)
            out.append((0, y1 - SEP, self.width, y1))
        for c in range(self.cols + 1):
            x = c * (self.pw + SEP)
            out.append((x, self.title_h, x + SEP, self.height))
        return out

    def norm(self, x, y):
        """Normalized sequencer position (0..1, y up) of pixel (x, y)."""
        return x / self.width, 1.0 - y / self.height

    def background(self, kinds, speeds=None, frames=None, key_frames=()):
        """The static frame: bands, separators, colour swatches and the speed traces.

        ``speeds``: dict kind -> (n,) °/frame at ``frames`` (n,), all traces on one scale,
        with a grey tick at each of ``key_frames`` in range.
        Returns the canvas and, with speeds, dict kind -> (x of the first frame, x of the last).
        """
        c = Canvas(self.width, self.height, SEPARATOR)
        c.rect(0, 0, self.width, self.title_h, BAND)
        ends = {}
        vmax = max(float(np.max(v)) for v in speeds.values()) * 1.05 if speeds else None
        for i, kind in enumerate(kinds):
            x0, y0, x1, y1 = self.caption(i)
            c.rect(x0, y0, x1, y1, BAND)
            lx0, ly0, _, ly1 = self.label_line(i)
            sw = self.line // 2
            c.rect(lx0 + sw // 2, (ly0 + ly1) // 2 - sw // 2, lx0 + sw // 2 + sw, (ly0 + ly1) // 2 + sw // 2,
                   COLORS.get(kind, TRACE))
            if speeds:
                tx0, ty0, tx1, ty1 = self.trace(i)
                mini, fx = mini_trace(frames, speeds[kind], tx1 - tx0, ty1 - ty0, vmax or 1.0,
                                      COLORS.get(kind, TRACE), BAND, key_frames)
                c.pixels[ty0:ty1, tx0:tx1] = mini.pixels
                ends[kind] = (tx0 + float(fx(frames[0])), tx0 + float(fx(frames[-1])))
        for r in self.separators():
            c.rect(*r, SEPARATOR)
        return c, ends
