"""Render Comparison Clip: the twins side by side in one labelled MP4 (H.264)."""

from dataclasses import dataclass

import bpy

from ...problems import Refused, refusal
from ...progress import Progress
from ..compare.twins import PANELS, SMOOTHED, panel_twins
from ..output import clip
from ..output.clip import clip_request
from ..output.report_inputs import clip_labels, clip_speeds
from .result import REFUSED, Result, refused

__all__ = ["ClipOptions", "ClipResult", "prepare", "op"]


@dataclass(frozen=True)
class ClipOptions:
    """What the clip shows. ``fps`` None: the scene's; ``frame_start``/``frame_end`` None: the first
    and last key pose's; ``panels`` None: every twin (the Smoothed one where Compare made it)."""

    filepath: str = "//comparison.mp4"
    engine: str = "BLENDER_WORKBENCH"
    panel_width: int = 480
    panel_height: int = 270
    fps: float = None
    frame_start: int = None
    frame_end: int = None
    keep_panels: bool = False
    panels: tuple = None
    show_speed: bool = False


@dataclass
class ClipResult(Result):
    """``output``: the clip written."""

    target: object = None
    output: str = None


def prepare(target, options, scene=None):
    """``(twins, request)`` of the clip of ``target``'s comparison, every value checked; raises
    ``ValueError`` with the reason."""
    twins = panel_twins(target.name)
    if not twins:
        raise Refused([refusal(f"'{target.name}' has no comparison twins: run Compare first", target.name)])
    first, last = options.frame_start, options.frame_end
    if first is None or last is None:
        frames = sorted(p.frame for p in target.settings.keys)
        if not frames:
            raise Refused([refusal(f"'{target.name}' has no key poses: capture them, or give a frame range", target.name)])
        first = int(frames[0]) if first is None else first
        last = int(frames[-1]) if last is None else last
    sc = scene or bpy.context.scene
    chosen = set(PANELS) if options.panels is None else set(options.panels)
    # Smoothed is a panel where Compare made its twin (Smooth above 0), and only there
    panels = [k for k in PANELS if k in chosen and (k in twins or k != SMOOTHED)]
    req = clip_request(options.filepath, first, last, options.engine, options.panel_width, options.panel_height,
                       options.fps, f"{sc.name}: {target.name}", panels, options.keep_panels, sc)
    req.validate(twins)
    if options.show_speed:
        req.speeds, req.key_frames = clip_speeds({k: twins[k] for k in panels}, first, last, target)
    return twins, req


def op(targets, options, progress=None, context=None):
    """Render the clip of ``targets[0]``'s comparison. ``progress(done, total, message)``: called at
    each step; headless, the render's progress line is shown on stderr as well. Refused (nothing
    replaced) when a value is out of range, the render fails or is interrupted (Ctrl-C)."""
    context = context or bpy.context
    target = targets[0]
    try:
        twins, req = prepare(target, options, context.scene)
    except REFUSED as exc:
        return refused(ClipResult, exc, target=target)
    session = clip.Session(context)
    ok = False
    # headless, the window manager's progress prints nothing: our own line (one updating line on a terminal)
    shown = Progress(weights=clip.step_frames(req, twins)) if bpy.app.background else None
    try:
        for done, total, message in clip.render_steps(context.scene, twins, clip_labels(target), req):
            if progress is not None:
                progress(done, total, message)
            if shown is not None:
                shown(done, total, message)
        ok = True
    except (ValueError, RuntimeError, OSError) as exc:
        why = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        return refused(ClipResult, refusal(f"Rendering failed: {why}"), target=target)
    except KeyboardInterrupt:                     # Ctrl-C in a terminal: as Esc in the UI
        return refused(ClipResult, refusal("Comparison render interrupted; no output was replaced"), target=target)
    finally:
        session.restore(req, ok)
    return ClipResult(target=target, output=req.output)
