"""A small RGBA canvas with vectorized lines, rectangles and bitmap text (numpy only).

Pixels are float32 RGBA in ``[0, 1]``, row 0 at the top. Blender's image API stores
rows bottom-up; :func:`Canvas.blender_pixels` flips them.
"""

import numpy as np

from .font import GLYPH_H, GLYPH_W, glyph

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

    def text(self, x, y, string, color=(0, 0, 0, 1), scale=1, anchor="left"):
        """Draw ``string`` with its top-left corner at (x, y); ``anchor`` left/center/right."""
        advance = (GLYPH_W + 1) * scale
        total = advance * len(string) - scale
        if anchor == "center":
            x -= total // 2
        elif anchor == "right":
            x -= total
        for i, ch in enumerate(string):
            g = np.kron(glyph(ch), np.ones((scale, scale), dtype=bool))
            gx, gy = int(x + i * advance), int(y)
            ys, xs = np.nonzero(g)
            xs, ys = xs + gx, ys + gy
            ok = (xs >= 0) & (xs < self.width) & (ys >= 0) & (ys < self.height)
            self.pixels[ys[ok], xs[ok]] = color

    @staticmethod
    def text_size(string, scale=1):
        return (GLYPH_W + 1) * scale * len(string) - scale, GLYPH_H * scale

    def blender_pixels(self):
        """Flat float32 RGBA, bottom row first, as ``Image.pixels.foreach_set`` wants."""
        return np.ascontiguousarray(self.pixels[::-1]).ravel()
