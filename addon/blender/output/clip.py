"""Comparison clips: each twin rendered as its own image sequence, then composed.

Farm-friendly by construction: :func:`prepare_panels` adds one scene per twin ("QF
Panel Euler", ...) whose camera, resolution, engine and output path are set, so any
chunk of any panel renders with plain ``blender -b file.blend -S "QF Panel Euler"
-s 1 -e 50 -a`` on a machine without Quaternion Flight; :func:`compose` then
lays the sequences out in a grid (:mod:`addon.render.layout`) with a caption band under each
picture, the frame number and timecode, and optionally each twin's live speed and a
speed trace with a moving cursor, all as sequencer strips (text, image and a keyed
cursor), and encodes the MP4 at the scene's frame rate (``fps / fps_base``).

Any frame range works, frame 0 and negative frames included: Blender clamps a scene's
``frame_start`` at 0, so frames below 0 are rendered one still at a time.

Work is a generator of steps (:func:`render_steps`), so the headless operator runs
it to the end while the UI one runs a step per timer tick and stops on Esc; either
way :class:`Session` puts every changed scene and setting back.
"""

import os
import shutil
import tempfile

import bpy

from ... import files, options
from ...problems import Refused, refusal
from ...render.images import png_size
from ...render.layout import Layout, grid
from ..animation.twin_marks import panel_camera, render_only
from .captions import compose_strips, frame_file, timecode
from .vse import eevee_id, set_mp4, set_png

__all__ = ["ClipRequest", "clip_request", "render_chunks", "step_frames", "PANEL_PREFIX", "panel_dir", "panel_file", "frame_file", "prepare_panels",
           "remove_panels", "compose", "render_steps", "Session", "grid", "timecode", "Layout"]

PANEL_PREFIX = "QF Panel "
COMPOSE_SCENE = "QF Compose"


class ClipRequest:
    def __init__(self, output, frame_start, frame_end, engine="BLENDER_WORKBENCH", panel_width=480,
                 panel_height=270, fps=24, title="", panels=None, keep_panels=False, chunk=25, speeds=None,
                 fps_base=1.0):
        self.output = os.path.abspath(output)
        self.frame_start, self.frame_end = int(frame_start), int(frame_end)
        self.engine = eevee_id() if engine in ("BLENDER_EEVEE", "BLENDER_EEVEE_NEXT", "EEVEE") else engine
        self.panel_width, self.panel_height = int(panel_width), int(panel_height)
        self.fps, self.fps_base, self.title, self.panels = int(fps), float(fps_base), title, panels
        self.keep_panels, self.chunk = keep_panels, int(chunk)
        self.speeds = speeds          # (frames (n,), kind -> (n,) °/frame) to show per panel, or None
        self.key_frames = ()          # key frames to tick on the speed traces
        # Where the panel sequences go: beside the clip (farm, --keep-panels), or a private
        # temporary folder for a one-shot render (set by render_steps, removed by Session).
        self.panel_root = os.path.splitext(self.output)[0] + "_panels"
        self.temporary_root = False

    def panel_dir(self, kind):
        return panel_dir(self.output, kind, self.panel_root)

    def validate(self, twins):
        if not twins:
            raise Refused([refusal("no comparison twins: run Compare first")])
        if self.panels is not None:
            unknown = sorted(set(self.panels) - set(twins))
            most = max(len(twins), 2)
            if unknown or not 2 <= len(self.panels) <= most:
                raise Refused([refusal(f"panels must be 2 to {most} of {', '.join(k.lower() for k in twins)}, "
                                       f"got {', '.join(p.lower() for p in self.panels) or 'none'}",
                                       *(p.lower() for p in unknown))])
        if not (1 <= self.fps <= 1000 and self.fps_base > 0):
            raise Refused([refusal(f"frame rate {self.fps}/{self.fps_base:g} is not a frame rate: fps 1 to 1000, "
                                   "fps_base above 0", "fps", "fps_base")])
        if self.frame_end < self.frame_start:
            raise Refused([refusal(f"the frame range {self.frame_start}-{self.frame_end} is empty", "frame_start", "frame_end")])
        if self.panel_width % 2 or self.panel_height % 2 or self.panel_width < 16 or self.panel_height < 16:
            raise Refused([refusal(f"panel size {self.panel_width}×{self.panel_height} must be even and at "
                                   "least 16 (H.264 needs even sizes)", "panel_width", "panel_height")])
        if self.engine not in ("BLENDER_WORKBENCH", "CYCLES", eevee_id()):
            raise Refused([refusal(f"unknown engine {self.engine!r}: use BLENDER_WORKBENCH, EEVEE or CYCLES", "engine")])
        files.check_output(self.output, "output", (".mp4",))
        if self.keep_panels:
            kinds = self.panels if self.panels is not None else list(twins)
            for kind in kinds:
                d = self.panel_dir(kind)
                files.check_output(d, "panel folder", folder=True)
                if os.path.isdir(d) and os.listdir(d):
                    raise Refused([refusal(f"keeping the panels would replace the images in {d}: "
                                           "move them away or choose another output", d)])


def clip_request(output, first, last, engine, width, height, fps, title, panels, keep_panels, scene=None):
    """A :class:`ClipRequest` with every number checked against
    :mod:`addon.options` (raises ``ValueError`` naming the setting and its range).
    ``fps`` None: ``scene``'s own frame rate (fps / fps_base, e.g. 29.97)."""
    first, last = options.check_frame_range(first, last, "frame range")
    width, height = options.PANEL_SIZE.check(width, "Panel Width"), options.PANEL_SIZE.check(height, "Panel Height")
    if fps is None:
        fps, fps_base = scene.render.fps, scene.render.fps_base
    else:
        fps, fps_base = options.fps_pair(options.FPS.check(fps, "Frame Rate"))
    output = files.check_output(files.blend_relative(output, bpy.data.filepath, "Output"), "Output", (".mp4",))
    return ClipRequest(output, first, last, engine, width, height, fps, title,
                            panels=panels, keep_panels=keep_panels, fps_base=fps_base)


def panel_dir(output, kind, root=None):
    """Folder of one twin's image sequence: ``root`` (default ``<output>_panels``, beside the clip)."""
    return os.path.join(root or os.path.splitext(output)[0] + "_panels", kind.lower())


def panel_file(output, kind, frame, root=None):
    return os.path.join(panel_dir(output, kind, root), frame_file(frame))


def prepare_panels(source, twins, req):
    """One scene per twin, sharing the source scene's objects and world. Returns kind -> scene."""
    scenes = {}
    for kind, twin in twins.items():
        name = PANEL_PREFIX + kind.title()
        camera = panel_camera(twin, source)          # a bone twin: the camera it carries, or the scene's
        old = bpy.data.scenes.get(name)
        if old is not None:
            bpy.data.scenes.remove(old)
        sc = bpy.data.scenes.new(name)
        for child in source.collection.children:
            sc.collection.children.link(child)
        for o in source.collection.objects:
            sc.collection.objects.link(o)
        sc.world = source.world
        sc.camera = camera
        sc["qflight_panel_twin"] = twin.name
        sc.render.engine = req.engine
        sc.render.resolution_x, sc.render.resolution_y = req.panel_width, req.panel_height
        sc.render.resolution_percentage = 100
        sc.render.fps, sc.render.fps_base = req.fps, req.fps_base
        sc.frame_start, sc.frame_end = max(req.frame_start, 0), max(req.frame_end, 0)
        sc.view_settings.view_transform = "Standard"
        sh, src = sc.display.shading, source.display.shading
        sh.light, sh.color_type = src.light, src.color_type
        sh.show_shadows, sh.show_cavity = src.show_shadows, src.show_cavity
        if req.engine == "CYCLES":
            sc.cycles.samples = 16
        elif req.engine == eevee_id():
            sc.eevee.taa_render_samples = 8
        set_png(sc, os.path.join(req.panel_dir(kind), "f_"))     # Blender makes the folder when rendering
        sc["qflight_panel"] = kind
        scenes[kind] = sc
    return scenes


def remove_panels():
    for sc in [s for s in bpy.data.scenes if s.get("qflight_panel") or s.name == COMPOSE_SCENE]:
        bpy.data.scenes.remove(sc)


def render_chunk(scene, first, last):
    """Render frames first..last of one panel scene (as a farm worker's ``-a`` would).

    Frames below 0 (which a scene's range cannot hold) are rendered as stills, one at
    a time, with the panel scene made the window's scene for the call (a still of a
    scene that is not the window's ignores its current frame). Only the panel's own twin
    renders (``twin_marks.render_only``).
    """
    with render_only(bpy.data.objects.get(scene.get("qflight_panel_twin", "")) or scene.camera):
        _render_frames(scene, first, last)


def _render_frames(scene, first, last):
    keep = scene.frame_start, scene.frame_end, scene.render.filepath, scene.frame_current
    folder = os.path.dirname(bpy.path.abspath(keep[2]))
    try:
        if first < 0:
            window = bpy.context.window
            if window is None:
                raise Refused([refusal(f"frames below 0 ({first}) need a window to render in", f"frames {first}-{min(last, -1)}")])
            shown = window.scene
            window.scene = scene
            try:
                for f in range(first, min(last, -1) + 1):
                    scene.frame_set(f)
                    scene.render.filepath = os.path.join(folder, os.path.splitext(frame_file(f))[0])
                    bpy.ops.render.render(write_still=True, scene=scene.name)
            finally:
                window.scene = shown
            scene.render.filepath = keep[2]
        if last >= 0:
            scene.frame_start, scene.frame_end = max(first, 0), last
            bpy.ops.render.render(animation=True, scene=scene.name)
    finally:
        scene.frame_start, scene.frame_end, scene.render.filepath = keep[:3]
        scene.frame_set(keep[3])


def compose(output, kinds, labels, frame_start, frame_end, panel_width, panel_height, fps, title="",
            fps_base=1.0, root=None, speeds=None, key_frames=()):
    """Lay the panel sequences (in ``root``, default ``<output>_panels``) out
    (:class:`~.layout.Layout`), caption them, encode ``output`` (MP4).

    ``speeds``: ``(frames, dict kind -> (n,) °/frame)``, shown as a readout and a trace
    with a cursor under each panel (``key_frames`` ticked on the traces), or None. The
    clip is written under a temporary name and renamed at the end
    (:func:`addon.files.atomic_path`), so a failed encode never leaves a half-written file
    under the final name, and an old clip stays until the new one is complete.
    """
    files.check_output(output, "output", (".mp4",))
    frames = list(range(frame_start, frame_end + 1))
    n = len(frames)
    for kind in kinds:
        missing = [f for f in frames if not os.path.isfile(panel_file(output, kind, f, root))]
        if missing:
            raise Refused([refusal(f"panel {kind.lower()} lacks frames {missing[0]}…{missing[-1]} "
                                   f"({len(missing)} of {n}): render them first",
                                   kind.lower(), f"frames {missing[0]}-{missing[-1]}")])
        size = png_size(panel_file(output, kind, frames[0], root))
        if size != (panel_width, panel_height):
            raise Refused([refusal(f"panel {kind.lower()} was rendered at {size[0]}x{size[1]}, not the clip's "
                                   f"{panel_width}x{panel_height}: compose with the panel size it was prepared with",
                                   kind.lower())])
    lay = Layout(len(kinds), panel_width, panel_height, show_speed=speeds is not None)
    old = bpy.data.scenes.get(COMPOSE_SCENE)
    if old is not None:
        bpy.data.scenes.remove(old)
    sc = bpy.data.scenes.new(COMPOSE_SCENE)
    work = tempfile.mkdtemp(prefix="qflight_compose_")        # the background and cursor images
    try:
        sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = lay.width, lay.height, 100
        sc.render.fps, sc.render.fps_base = fps, fps_base
        sc.frame_start, sc.frame_end = 1, n
        sc.view_settings.view_transform = "Standard"      # else the PNGs are tone-mapped again
        compose_strips(sc, lay, [panel_dir(output, k, root) for k in kinds], work, kinds, labels, frames,
                       title, speeds, key_frames)
        with files.atomic_path(output) as tmp:
            set_mp4(sc, tmp)
            bpy.ops.render.render(animation=True, scene=sc.name)
    finally:
        shutil.rmtree(work, ignore_errors=True)
        action = sc.animation_data.action if sc.animation_data else None
        bpy.data.scenes.remove(sc)
        if action is not None and action.users == 0:
            bpy.data.actions.remove(action)
    return output


class Session:
    """Remembers what a clip render changes and puts it back on success, failure or cancel."""

    def __init__(self, context):
        self.window = context.window
        self.scene = context.window.scene if context.window else context.scene
        self.frame = (self.scene.frame_current, self.scene.frame_subframe)

    def restore(self, req, success):
        remove_panels()
        if self.window is not None and self.window.scene != self.scene:
            self.window.scene = self.scene
        self.scene.frame_set(self.frame[0], subframe=self.frame[1])
        # Delete only what this render made: its private panel folder, or, when keeping
        # the panels failed half-way, the panel folders it filled (they were empty before).
        if req.temporary_root:
            shutil.rmtree(req.panel_root, ignore_errors=True)
        elif not success:
            for d in reversed(getattr(req, "made_dirs", [])):
                shutil.rmtree(d, ignore_errors=True)


def render_chunks(req, kinds):
    """The chunks a one-shot render renders, in order: ``(kind, first, last)``; composing follows."""
    return [(k, f, min(f + req.chunk - 1, req.frame_end))
            for k in kinds for f in range(req.frame_start, req.frame_end + 1, req.chunk)]


def step_frames(req, twins):
    """Frames of each step of :func:`render_steps` (each chunk's, then the composed clip's): a list."""
    kinds = [k for k in twins if req.panels is None or k in req.panels]
    return [last - first + 1 for _, first, last in render_chunks(req, kinds)] + [req.frame_end - req.frame_start + 1]


def render_steps(source, twins, labels, req):
    """Generator of (done, total, message): prepare, render every chunk of every panel, compose."""
    req.validate(twins)
    kinds = [k for k in twins if req.panels is None or k in req.panels]
    if req.keep_panels:
        req.made_dirs = [d for d in [req.panel_root] + [req.panel_dir(k) for k in kinds] if not os.path.exists(d)]
        for d in req.made_dirs:
            os.makedirs(d, exist_ok=True)
    else:
        req.panel_root, req.temporary_root = tempfile.mkdtemp(prefix="qflight_panels_"), True
    scenes = prepare_panels(source, {k: twins[k] for k in kinds}, req)
    chunks = render_chunks(req, kinds)
    total = len(chunks) + 1
    for i, (kind, first, last) in enumerate(chunks):
        yield i, total, f"rendering {labels[kind]} frames {first}-{last}"
        render_chunk(scenes[kind], first, last)
    yield len(chunks), total, "composing the clip"
    compose(req.output, kinds, labels, req.frame_start, req.frame_end, req.panel_width, req.panel_height,
            req.fps, req.title, fps_base=req.fps_base, root=req.panel_root, speeds=req.speeds,
            key_frames=req.key_frames)
    yield total, total, f"wrote {req.output}"
