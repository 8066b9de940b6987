"""Numpy canvases to PNG through Blender's image API (no other dependency)."""

import os

import bpy

__all__ = ["save_png"]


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
