"""Comparison clips: each twin rendered as its own image sequence, then composed.

Farm-friendly by construction: :func:`prepare_panels` adds one scene per twin ("QF
Panel Euler", ...) whose camera, resolution, engine and output path are set, so any
chunk of any panel renders with plain ``blender -b file.blend -S "QF Panel Euler"
-s 1 -e 50 -a`` on a machine without Quaternion Flight; :func:`compose` then
lays the sequences out in a grid with labels and a title and encodes the MP4.

Work is a generator of steps (:func:`render_steps`), so the headless operator runs
it to the end while the UI one runs a step per timer tick and stops on Esc; either
way :class:`Session` puts every changed scene and setting back.
"""

import os
import shutil
import tempfile

import bpy

from .. import files
from .vse import add_text, eevee_id, set_mp4, set_png, strips_of

__all__ = ["ClipRequest", "PANEL_PREFIX", "panel_dir", "prepare_panels", "remove_panels",
           "compose", "render_steps", "Session", "grid"]

PANEL_PREFIX = "QF Panel "
COMPOSE_SCENE = "QF Compose"
TITLE_H = 40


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
        self.speeds = speeds          # kind -> {frame: °/frame} to print on each panel, or None
        # Where the panel sequences go: beside the clip (farm, --keep-panels), or a private
        # temporary folder for a one-shot render (set by render_steps, removed by Session).
        self.panel_root = os.path.splitext(self.output)[0] + "_panels"
        self.temporary_root = False

    def panel_dir(self, kind):
        return panel_dir(self.output, kind, self.panel_root)

    def validate(self, twins):
        if not twins:
            raise ValueError("no comparison twins: run Compare first")
        if self.panels is not None:
            unknown = sorted(set(self.panels) - set(twins))
            if unknown or not 2 <= len(self.panels) <= 4:
                raise ValueError(f"panels must be 2 to 4 of {', '.join(k.lower() for k in twins)}, "
                                 f"got {', '.join(p.lower() for p in self.panels) or 'none'}")
        if self.frame_end < self.frame_start:
            raise ValueError(f"the frame range {self.frame_start}-{self.frame_end} is empty")
        if self.panel_width % 2 or self.panel_height % 2 or self.panel_width < 16 or self.panel_height < 16:
            raise ValueError(f"panel size {self.panel_width}×{self.panel_height} must be even and at "
                             "least 16 (H.264 needs even sizes)")
        if self.engine not in ("BLENDER_WORKBENCH", "CYCLES", eevee_id()):
            raise ValueError(f"unknown engine {self.engine!r}: use BLENDER_WORKBENCH, EEVEE or CYCLES")
        files.check_output(self.output, "output", (".mp4",))
        if self.keep_panels:
            kinds = self.panels if self.panels is not None else list(twins)
            for kind in kinds:
                d = self.panel_dir(kind)
                files.check_output(d, "panel folder", folder=True)
                if os.path.isdir(d) and os.listdir(d):
                    raise ValueError(f"keeping the panels would replace the images in {d}: "
                                     "move them away or choose another output")


def panel_dir(output, kind, root=None):
    """Folder of one twin's image sequence: ``root`` (default ``<output>_panels``, beside the clip)."""
    return os.path.join(root or os.path.splitext(output)[0] + "_panels", kind.lower())


def grid(n):
    """(columns, rows) for n panels: 2 side by side, 3-4 as 2×2."""
    return (n, 1) if n <= 2 else (2, 2)


def prepare_panels(source, twins, req):
    """One scene per twin, sharing the source scene's objects and world. Returns kind -> scene."""
    scenes = {}
    for kind, twin in twins.items():
        name = PANEL_PREFIX + kind.title()
        old = bpy.data.scenes.get(name)
        if old is not None:
            bpy.data.scenes.remove(old)
        sc = bpy.data.scenes.new(name)
        for child in source.collection.children:
            sc.collection.children.link(child)
        for o in source.collection.objects:
            sc.collection.objects.link(o)
        sc.world = source.world
        sc.camera = twin
        sc.render.engine = req.engine
        sc.render.resolution_x, sc.render.resolution_y = req.panel_width, req.panel_height
        sc.render.resolution_percentage = 100
        sc.render.fps, sc.render.fps_base = req.fps, req.fps_base
        sc.frame_start, sc.frame_end = req.frame_start, req.frame_end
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
    """Render frames first..last of one panel scene (as a farm worker's ``-a`` would)."""
    keep = scene.frame_start, scene.frame_end
    scene.frame_start, scene.frame_end = first, last
    try:
        bpy.ops.render.render(animation=True, scene=scene.name)
    finally:
        scene.frame_start, scene.frame_end = keep


def compose(output, kinds, labels, frame_start, frame_end, panel_width, panel_height, fps, title="",
            fps_base=1.0, root=None):
    """Lay the panel sequences (in ``root``, default ``<output>_panels``) out in a grid,
    label them, encode ``output`` (MP4).

    The clip is written under a temporary name and renamed at the end
    (:func:`addon.files.atomic_path`), so a failed encode never leaves a half-written
    file under the final name, and an old clip stays until the new one is complete.
    """
    files.check_output(output, "output", (".mp4",))
    n = frame_end - frame_start + 1
    for kind in kinds:
        missing = [f for f in range(frame_start, frame_end + 1)
                   if not os.path.isfile(os.path.join(panel_dir(output, kind, root), f"f_{f:04d}.png"))]
        if missing:
            raise ValueError(f"panel {kind.lower()} lacks frames {missing[0]}…{missing[-1]} "
                             f"({len(missing)} of {n}): render them first")
    cols, rows = grid(len(kinds))
    width, height = cols * panel_width, rows * panel_height + TITLE_H
    old = bpy.data.scenes.get(COMPOSE_SCENE)
    if old is not None:
        bpy.data.scenes.remove(old)
    sc = bpy.data.scenes.new(COMPOSE_SCENE)
    try:
        sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = width, height, 100
        sc.render.fps, sc.render.fps_base = fps, fps_base
        sc.frame_start, sc.frame_end = 1, n
        sc.view_settings.view_transform = "Standard"      # else the PNGs are tone-mapped again
        strips = strips_of(sc)
        for i, kind in enumerate(kinds):
            col, row = i % cols, i // cols
            d = panel_dir(output, kind, root)
            s = strips.new_image(name=kind, filepath=os.path.join(d, f"f_{frame_start:04d}.png"),
                                 channel=1 + i, frame_start=1, fit_method="ORIGINAL")
            for f in range(frame_start + 1, frame_end + 1):
                s.elements.append(f"f_{f:04d}.png")
            s.transform.offset_x = (col + 0.5) * panel_width - width / 2
            s.transform.offset_y = height / 2 - TITLE_H - (row + 0.5) * panel_height
            s.blend_type = "ALPHA_OVER"
            size = max(8, min(20, panel_height // 13))
            text = labels[kind]
            if len(text) * 0.6 * size > 0.9 * panel_width:          # too wide: the short name
                text = text.split(" (")[0]
            add_text(sc, "label_" + kind, text, 10 + i, 1, n, (col + 0.5) * panel_width / width,
                     1 - (TITLE_H + (row + 1) * panel_height - size) / height, size)
        title_size = max(8, min(24, int(width / max(len(title), 1) / 0.6)))
        add_text(sc, "title", title, 20, 1, n, 0.5, 1 - TITLE_H / 2 / height, title_size, box=None)
        with files.atomic_path(output) as tmp:
            set_mp4(sc, tmp)
            bpy.ops.render.render(animation=True, scene=sc.name)
    finally:
        bpy.data.scenes.remove(sc)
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


def annotate_speed(path, text, scale=2):
    """Print ``text`` (the live angular speed) into the top-left corner of a panel PNG."""
    from .images import load_canvas, save_png

    canvas = load_canvas(path)
    scale = max(1, min(scale, canvas.height // 60))
    tw, th = canvas.text_size(text, scale)
    canvas.rect(4, 4, 10 + tw, 10 + th, (0.0, 0.0, 0.0, 1.0))
    canvas.text(7, 7, text, (1.0, 1.0, 1.0, 1.0), scale)
    save_png(canvas, path)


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
    chunks = [(k, f, min(f + req.chunk - 1, req.frame_end))
              for k in kinds for f in range(req.frame_start, req.frame_end + 1, req.chunk)]
    total = len(chunks) + 1
    for i, (kind, first, last) in enumerate(chunks):
        yield i, total, f"rendering {labels[kind]} frames {first}-{last}"
        render_chunk(scenes[kind], first, last)
        if req.speeds is not None:
            for f in range(first, last + 1):
                annotate_speed(os.path.join(req.panel_dir(kind), f"f_{f:04d}.png"),
                               f"{req.speeds[kind][f]:5.2f} DEG/FRAME")
    yield len(chunks), total, "composing the clip"
    compose(req.output, kinds, labels, req.frame_start, req.frame_end, req.panel_width, req.panel_height,
            req.fps, req.title, fps_base=req.fps_base, root=req.panel_root)
    yield total, total, f"wrote {req.output}"
