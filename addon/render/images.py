"""Numpy canvases to PNG through Blender's image API (no other dependency)."""

import struct

import bpy

from .. import files

__all__ = ["save_png", "png_size"]

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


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


def png_size(path):
    """``(width, height)`` of a PNG file, read from its header (no decoding).

    Raises ``ValueError`` naming the file when it is not a PNG.
    """
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != _PNG_SIGNATURE or head[12:16] != b"IHDR":
        raise ValueError(f"{path} is not a PNG image")
    return struct.unpack(">II", head[16:24])
