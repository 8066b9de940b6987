"""A prepared file's comparison clip, composed after a farm rendered its panels.

``render --prepare`` saves one "QF Panel <twin>" scene per comparison twin, the Smoothed one
included where Compare made it (:func:`prepare_farm_panels`: an object's twins and a pose bone's
alike, each scene made to render alone with plain Blender); a farm renders their image sequences
(``addon/farm/comparison_job.yaml``); :func:`compose_prepared`, in that file, reads
what the panels were prepared with (twins, panel size, frame rate, the flight's
labels and title) and calls :func:`.clip.compose`.
"""

import bpy

from ... import options
from ...problems import Refused, refusal
from ..animation.bone_target import source_target
from ..animation.twin_marks import render_alone
from ..compare.twins import PANELS
from . import clip
from .report_inputs import clip_labels, clip_speeds

__all__ = ["prepare_farm_panels", "prepared_panels", "prepared_job_values", "compose_prepared"]

_SHOW_SPEED = "qflight_show_speed"         # on a prepared panel scene: compose with the speed readouts


def prepare_farm_panels(source, twins, req, show_speed=False):
    """The panel scenes of ``twins`` (:func:`.clip.prepare_panels`), each made to render with plain Blender
    exactly what the one-shot clip renders in it (:func:`..animation.twin_marks.render_alone`): a file
    to save for a farm, not to go on working in. ``show_speed``: the composed clip shows the live
    speed readouts (:func:`compose_prepared`). Returns kind -> scene."""
    scenes = clip.prepare_panels(source, twins, req)
    render_alone({scenes[k]: twins[k] for k in scenes})
    for sc in scenes.values():
        sc[_SHOW_SPEED] = bool(show_speed)
    return scenes


def prepared_panels():
    """kind -> panel scene of the open file, in the comparison's twin order."""
    found = {sc["qflight_panel"]: sc for sc in bpy.data.scenes if sc.get("qflight_panel") in PANELS}
    return {k: found[k] for k in PANELS if k in found}


def _source(scenes):
    """The compared target of the panel scenes (an object, or a pose bone) and the user's scene it is in."""
    sc = next(iter(scenes.values()))
    twin = bpy.data.objects.get(sc.get("qflight_panel_twin", "")) or sc.camera
    source = source_target(twin) if twin is not None else None
    if source is None:
        raise Refused([refusal(f"the panel scene '{sc.name}' shows no comparison twin of an object or bone "
                               "in this file", sc.name)])
    home = next((s for s in source.id.users_scene if not s.get("qflight_panel")), None)
    return source, home


def prepared_job_values(output):
    """Job parameter values for the open prepared file and the clip ``output``."""
    scenes = prepared_panels()
    if not scenes:
        raise Refused([refusal("this file has no panel scenes ('QF Panel …'): prepare it with render --prepare")])
    first = next(iter(scenes.values()))
    return {"FrameStart": first.frame_start, "FrameEnd": first.frame_end, "Output": output}, \
        [k.title() for k in scenes]


def compose_prepared(output, frame_start=None, frame_end=None, show_speed=None):
    """Compose the rendered panels of the open prepared file into ``output`` (MP4).

    The frame range defaults to the one the panels were prepared with, ``show_speed`` (the live
    speed readouts) to what they were prepared with. Raises ``ValueError`` when the file has no
    panel scenes or a panel lacks frames.
    """
    scenes = prepared_panels()
    if not scenes:
        raise Refused([refusal("this file has no panel scenes ('QF Panel …'): prepare it with render --prepare")])
    source, home = _source(scenes)
    sc = next(iter(scenes.values()))
    first = sc.frame_start if frame_start is None else int(frame_start)
    last = sc.frame_end if frame_end is None else int(frame_end)
    first, last = options.check_frame_range(first, last, "the frame range")
    title = f"{home.name if home else sc.name}: {source.name}"
    speeds, key_frames = None, ()
    if any(s.get(_SHOW_SPEED) for s in scenes.values()) if show_speed is None else show_speed:
        twins = {k: bpy.data.objects.get(s.get("qflight_panel_twin", "")) for k, s in scenes.items()}
        speeds, key_frames = clip_speeds(twins, first, last, source)
    return clip.compose(bpy.path.abspath(output), list(scenes), clip_labels(source), first, last,
                        sc.render.resolution_x, sc.render.resolution_y, sc.render.fps, title,
                        fps_base=sc.render.fps_base, speeds=speeds, key_frames=key_frames)
