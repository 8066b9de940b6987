"""Numpy canvases to PNG through Blender's image API (no other dependency)."""

import bpy

from .. import files

__all__ = ["save_png"]


def save_png(canvas, path):
    """Write ``canvas`` (an ``addon.render.raster.Canvas``) to ``path`` as an 8-bit RGBA PNG,
    atomically (:func:`addon.files.atomic_path`); a folder at ``path`` is refused."""
    path = files.check_output(path, "the image", (".png",))
    img = bpy.data.images.new("qflight_plot", canvas.width, canvas.height, alpha=True)
    try:
        img.colorspace_settings.name = "sRGB"
        img.pixels.foreach_set(canvas.blender_pixels())
        with files.atomic_path(path) as tmp:
            img.filepath_raw = tmp
            img.file_format = "PNG"
            img.save()
    finally:
        bpy.data.images.remove(img)
    return path
