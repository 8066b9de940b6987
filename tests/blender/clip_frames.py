"""Read frames back from a rendered clip through Blender's own decoder (a VSE movie strip), and a
rendered image's pixels."""

import os
import tempfile

import bpy
import numpy as np

from addon.blender.output.vse import set_png, strips_of


def clip_frame(path, frame):
    """RGB float array (height, width, 3), row 0 at the top, of frame ``frame`` (1-based)."""
    sc = bpy.data.scenes.new("qf_decode")
    try:
        strips = strips_of(sc)
        s = strips.new_movie(name="m", filepath=path, channel=1, frame_start=1)
        w, h = s.elements[0].orig_width, s.elements[0].orig_height
        sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = w, h, 100
        sc.view_settings.view_transform = "Standard"
        sc.frame_start = sc.frame_end = frame
        out = tempfile.mkdtemp(prefix="qf_frame_")
        set_png(sc, os.path.join(out, "f_"))
        bpy.ops.render.render(animation=True, scene=sc.name)
        img = bpy.data.images.load(os.path.join(out, f"f_{frame:04d}.png"))
        px = np.empty(w * h * 4, dtype=np.float32)
        img.pixels.foreach_get(px)
        bpy.data.images.remove(img)
        return px.reshape(h, w, 4)[::-1, :, :3]
    finally:
        bpy.data.scenes.remove(sc)


def pixels(path):
    """RGB float array (height, width, 3) of a rendered image (rows as Blender stores them)."""
    im = bpy.data.images.load(str(path))
    try:
        return np.array(im.pixels[:]).reshape(im.size[1], im.size[0], 4)[..., :3]
    finally:
        bpy.data.images.remove(im)
