"""Numpy canvases to PNG files, written by this module (zlib; no bpy, no other dependency)."""

import struct
import zlib

import numpy as np

from .. import files

__all__ = ["save_png", "png_size", "png_bytes"]

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png_bytes(canvas):
    """An 8-bit RGBA PNG (bytes) of ``canvas`` (an ``addon.render.raster.Canvas``, top row first;
    values clipped to 0..1 and rounded as Blender's sRGB byte buffer does)."""
    rgba = np.clip(np.asarray(canvas.pixels, dtype=np.float64), 0.0, 1.0)
    h, w = rgba.shape[:2]
    raw = np.empty((h, 1 + 4 * w), dtype=np.uint8)
    raw[:, 0] = 0                                          # filter type None on every row
    raw[:, 1:] = np.floor(rgba * 255.0 + 0.5).astype(np.uint8).reshape(h, 4 * w)
    header = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    return (_PNG_SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(raw.tobytes(), 6))
            + _chunk(b"IEND", b""))


def save_png(canvas, path):
    """Write ``canvas`` to ``path`` as an 8-bit RGBA PNG, atomically (:func:`addon.files.atomic_path`);
    a folder at ``path`` is refused."""
    path = files.check_output(path, "the image", (".png",))
    data = png_bytes(canvas)
    with files.atomic_open(path, "wb") as f:
        f.write(data)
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
