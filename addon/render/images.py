"""Numpy canvases to and from PNG through Blender's image API (no other dependency)."""

import os

import bpy

__all__ = ["save_png", "load_canvas"]


def save_png(canvas, path):
    """Write ``canvas`` (an ``addon.render.raster.Canvas``) to ``path`` as an 8-bit RGBA PNG."""
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder) or not os.access(folder, os.W_OK):
        raise ValueError(f"cannot write to the folder {folder}")
    img = bpy.data.images.new("qflight_plot", canvas.width, canvas.height, alpha=True)
    try:
        img.colorspace_settings.name = "sRGB"
        img.pixels.foreach_set(canvas.blender_pixels())
        img.filepath_raw = path
        img.file_format = "PNG"
        img.save()
    finally:
        bpy.data.images.remove(img)
    return path


def load_canvas(path):
    """A :class:`~addon.render.raster.Canvas` holding the pixels of the image at ``path``."""
    import numpy as np

    from .raster import Canvas
    img = bpy.data.images.load(path)
    try:
        w, h = img.size
        px = np.empty(w * h * 4, dtype=np.float32)
        img.pixels.foreach_get(px)
    finally:
        bpy.data.images.remove(img)
    return Canvas.from_pixels(px.reshape(h, w, 4)[::-1].copy())
