"""Sequencer and output settings that differ between Blender 4.2, 4.5 and 5.0.

Which differ: strip collection names (``sequences`` → ``strips`` in 5.0), the ``new_effect``
signature, text placement, the video ``media_type`` and EEVEE's engine id.
"""

import bpy

__all__ = ["V5", "eevee_id", "strips_of", "add_text", "add_image", "set_png", "set_mp4"]

V5 = bpy.app.version >= (5, 0, 0)


def eevee_id():
    return "BLENDER_EEVEE" if V5 else "BLENDER_EEVEE_NEXT"


def strips_of(scene):
    sed = scene.sequence_editor or scene.sequence_editor_create()
    return sed.strips if hasattr(sed, "strips") else sed.sequences


def add_text(scene, name, text, channel, frame_start, length, x, y, size, color=(1, 1, 1, 1),
             box=(0, 0, 0, 0.6), anchor="CENTER"):
    """A text strip on [frame_start, frame_start + length) in Blender's own font.

    (x, y) is the normalized position (0..1, y up) of the text's ``anchor`` point:
    'LEFT', 'CENTER' or 'RIGHT' end of the line, vertically centred.
    """
    strips = strips_of(scene)
    if V5:
        t = strips.new_effect(name=name, type="TEXT", channel=channel, frame_start=frame_start, length=length)
    else:
        t = strips.new_effect(name=name, type="TEXT", channel=channel, frame_start=frame_start,
                              frame_end=frame_start + length)
    t.text, t.font_size, t.color = text, size, color
    t.use_box = box is not None
    if box is not None:
        t.box_color = box
    t.location = (x, y)
    if hasattr(t, "anchor_x"):
        t.anchor_x, t.anchor_y, t.alignment_x = anchor, "CENTER", anchor
    else:
        t.align_x, t.align_y = anchor, "CENTER"
    t.blend_type = "ALPHA_OVER"
    return t


def add_image(scene, name, filepath, channel, frame_start, center_x, center_y, files=()):
    """An image strip shown at its own size with its centre at pixel (center_x, center_y)
    of the output, y counted from the top; ``files``: further frames in the same folder."""
    strips = strips_of(scene)
    s = strips.new_image(name=name, filepath=filepath, channel=channel, frame_start=frame_start,
                         fit_method="ORIGINAL")
    for f in files:
        s.elements.append(f)
    r = scene.render
    s.transform.offset_x = center_x - r.resolution_x / 2
    s.transform.offset_y = r.resolution_y / 2 - center_y
    s.blend_type = "ALPHA_OVER"
    return s


def set_png(scene, prefix):
    """Render PNG stills (RGB) to ``prefix####.png``."""
    if V5:
        scene.render.image_settings.media_type = "IMAGE"
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    scene.render.filepath = prefix


def set_mp4(scene, path):
    """Render an H.264 MP4 to exactly ``path`` (every ffmpeg field set explicitly)."""
    if V5:
        scene.render.image_settings.media_type = "VIDEO"     # must come before FFMPEG on 5.0
    scene.render.image_settings.file_format = "FFMPEG"
    ff = scene.render.ffmpeg
    ff.format, ff.codec, ff.audio_codec = "MPEG4", "H264", "NONE"
    ff.constant_rate_factor, ff.ffmpeg_preset = "HIGH", "GOOD"
    ff.gopsize = 12
    scene.render.filepath = path
