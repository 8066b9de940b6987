"""A small RGBA canvas with vectorized lines, discs, polygons and bitmap text (numpy only).

Pixels are float32 RGBA in ``[0, 1]``, row 0 at the top. Blender's image API stores
rows bottom-up; :func:`Canvas.blender_pixels` flips them.
"""

import numpy as np

from .font import GLYPH_H, advance, glyph

__all__ = ["Canvas"]


class Canvas:
    def __init__(self, width, height, background=(1.0, 1.0, 1.0, 1.0)):
        if width < 1 or height < 1:
            raise ValueError(f"canvas size must be positive, got {width}×{height}")
        self.width, self.height = int(width), int(height)
        self.pixels = np.empty((self.height, self.width, 4), dtype=np.float32)
        self.pixels[:] = background

    @classmethod
    def from_pixels(cls, pixels):
        """Wrap an existing (height, width, 4) float32 array, row 0 at the top (no copy)."""
        c = cls.__new__(cls)
        c.pixels = pixels
        c.height, c.width = pixels.shape[:2]
        return c

    def rect(self, x0, y0, x1, y1, color):
        """Fill the pixel rectangle [x0, x1) × [y0, y1) (clipped)."""
        x0, x1 = sorted((int(max(0, x0)), int(min(self.width, x1))))
        y0, y1 = sorted((int(max(0, y0)), int(min(self.height, y1))))
        self.pixels[y0:y1, x0:x1] = color

    def polyline(self, xs, ys, color, width=1):
        """Draw connected segments through the points (pixel coordinates, floats).

        NaN points break the line: no segment is drawn to or from them.
        """
        xs, ys = np.asarray(xs, dtype=np.float64), np.asarray(ys, dtype=np.float64)
        finite = np.isfinite(xs) & np.isfinite(ys)
        if not finite.any():
            return
        x0, y0 = np.where(finite, xs, 0.0), np.where(finite, ys, 0.0)
        ok_seg = finite[:-1] & finite[1:]
        seg = np.where(ok_seg, np.maximum(np.ceil(np.hypot(np.diff(x0), np.diff(y0))), 1), 0).astype(int)
        idx = np.repeat(np.arange(len(seg)), seg)
        frac = (np.arange(seg.sum()) - np.repeat(np.cumsum(seg) - seg, seg)) / np.maximum(np.repeat(seg, seg), 1)
        px = np.concatenate([x0[idx] + frac * np.diff(x0)[idx], x0[finite]])
        py = np.concatenate([y0[idx] + frac * np.diff(y0)[idx], y0[finite]])
        r = (width - 1) // 2
        for dx in range(-r, width - r):
            for dy in range(-r, width - r):
                x = np.round(px).astype(int) + dx
                y = np.round(py).astype(int) + dy
                ok = (x >= 0) & (x < self.width) & (y >= 0) & (y < self.height)
                self.pixels[y[ok], x[ok]] = color

    def disc(self, x, y, r, color):
        """Fill the disc of radius ``r`` around (x, y)."""
        x0, x1 = int(max(0, np.floor(x - r))), int(min(self.width, np.ceil(x + r) + 1))
        y0, y1 = int(max(0, np.floor(y - r))), int(min(self.height, np.ceil(y + r) + 1))
        if x0 >= x1 or y0 >= y1:
            return
        yy, xx = np.mgrid[y0:y1, x0:x1]
        inside = (xx - x) ** 2 + (yy - y) ** 2 <= r * r
        self.pixels[y0:y1, x0:x1][inside] = color

    def polygon(self, xs, ys, color):
        """Fill the polygon through the points (even-odd rule, pixel centres)."""
        xs, ys = np.asarray(xs, dtype=np.float64), np.asarray(ys, dtype=np.float64)
        x0, x1 = int(max(0, np.floor(xs.min()))), int(min(self.width, np.ceil(xs.max()) + 1))
        y0, y1 = int(max(0, np.floor(ys.min()))), int(min(self.height, np.ceil(ys.max()) + 1))
        if x0 >= x1 or y0 >= y1:
            return
        yy, xx = np.mgrid[y0:y1, x0:x1] + 0.0
        inside = np.zeros(yy.shape, dtype=bool)
        for (ax, ay), (bx, by) in zip(zip(xs, ys), zip(np.roll(xs, 1), np.roll(ys, 1))):
            crosses = (ay > yy) != (by > yy)
            with np.errstate(divide="ignore", invalid="ignore"):
                xc = ax + (yy - ay) * (bx - ax) / (by - ay)
            inside ^= crosses & (xx < xc)
        self.pixels[y0:y1, x0:x1][inside] = color

    def arrowhead(self, x, y, dx, dy, size, color):
        """A filled triangle pointing along (dx, dy) with its tip at (x, y)."""
        n = np.hypot(dx, dy)
        if not n > 0:
            return
        ux, uy = dx / n, dy / n
        bx, by = x - size * ux, y - size * uy
        self.polygon([x, bx - 0.55 * size * uy, bx + 0.55 * size * uy],
                     [y, by + 0.55 * size * ux, by - 0.55 * size * ux], color)

    def text(self, x, y, string, color=(0, 0, 0, 1), scale=1, anchor="left", halo=None):
        """Draw ``string`` with its top-left corner at (x, y); ``anchor`` left/center/right.

        ``halo``: a colour drawn one font pixel around the letters first, so that text
        stays readable over lines.
        """
        total = self.text_size(string, scale)[0]
        if anchor == "center":
            x -= total // 2
        elif anchor == "right":
            x -= total
        if halo is not None:
            for dx, dy in ((-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (1, 1), (-1, 1), (1, -1)):
                self.text(x + dx * scale, y + dy * scale, string, halo, scale)
        gx = int(x)
        for ch in string:
            g = np.kron(glyph(ch), np.ones((scale, scale), dtype=bool))
            ys, xs = np.nonzero(g)
            xs, ys = xs + gx, ys + int(y)
            ok = (xs >= 0) & (xs < self.width) & (ys >= 0) & (ys < self.height)
            self.pixels[ys[ok], xs[ok]] = color
            gx += advance(ch) * scale

    @staticmethod
    def text_size(string, scale=1):
        """(width, height) in pixels of ``string`` at ``scale`` (height includes descenders)."""
        return max(sum(advance(ch) for ch in string) - 1, 0) * scale, GLYPH_H * scale

    def blender_pixels(self):
        """Flat float32 RGBA, bottom row first, as ``Image.pixels.foreach_set`` wants."""
        return np.ascontiguousarray(self.pixels[::-1]).ravel()
