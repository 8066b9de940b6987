"""The CLI's ``render`` command: a one-shot comparison clip, or one farm step (``--panel``,
``--compose``, ``--prepare [--job]``). Shared helpers in :mod:`.session`."""

import shlex

import bpy

from .. import files, names, options
from ..console import blender_reports
from ..blender.compare.twins import panel_twins
from ..blender.operations import render as render_op
from ..blender.output import clip
from ..blender.output.clip import clip_request
from ..blender.output.farm import prepare_farm_panels, prepared_job_values
from ..blender.output.report_inputs import clip_labels, clip_speeds
from .bones import compared_target
from .errors import MESSAGE, CliError
from .session import checked, object_of, open_blend, operation, output, save_blend, say

__all__ = ["cmd_render"]


def _render_request(args, target):
    """The farm's clip request for ``target`` (an object, or a pose bone): its key range unless
    ``--frames``, titled as the one-shot clip of it is."""
    frames = args.frames
    if frames is None:
        keys = sorted(p.frame for p in target.settings.keys)
        if not keys:
            raise CliError(f"'{target.name}' has no key poses: pass --frames A..B")
        frames = options.check_frame_range(int(keys[0]), int(keys[-1]))
    w, h = args.panel_size
    sc = bpy.context.scene
    return clip_request(args.output, frames[0], frames[-1], args.engine, w, h, args.fps,
                        f"{sc.name}: {target.name}", None, False, sc)


def cmd_render(args, folders):
    out = output(args.output, "--output", (".mp4",))
    prepare = output(args.prepare, "--prepare")
    job = output(getattr(args, "job", None), "--job", (".yaml", ".yml"))
    open_blend(args)
    obj = object_of(args)
    target = compared_target(obj, args.bone, "render")
    twins = panel_twins(target.name)            # the Smoothed twin too, where Compare made it
    if not twins:
        raise CliError(f"'{target.name}' has no comparison twins: run `compare` first")
    if not (args.panel or args.compose or args.prepare):
        w, h = args.panel_size
        first, last = args.frames if args.frames is not None else (None, None)
        options = render_op.ClipOptions(out, args.engine, w, h, args.fps, first, last, args.keep_panels,
                                        tuple(sorted(args.panels)) if args.panels else None, args.speed)
        folders.make_parent(out)
        operation(render_op.op, [target], options)
        print(out)
        return
    req = checked(_render_request, args, target)
    checked(req.validate, twins)
    checked(files.check_output, req.panel_root, "the panel folder of --output", folder=True)  # the farm's frames
    first, last = req.frame_start, req.frame_end
    try:
        if args.panel:
            kind = args.panel.upper()
            if kind not in twins:
                raise CliError(names.names_line(f"--panel {args.panel}: no such twin; accepted: ",
                                                [k.lower() for k in twins], limit=MESSAGE, kind="twin"))
            scenes = clip.prepare_panels(bpy.context.scene, {kind: twins[kind]}, req)
            say(f"rendering panel {args.panel} frames {first}..{last}")
            folders.make(clip.panel_dir(req.output, kind))
            with blender_reports():                  # Blender's per-frame log held back, as a one-shot render's
                clip.render_chunk(scenes[kind], first, last)
            clip.remove_panels()
        elif args.prepare:
            prepare_farm_panels(bpy.context.scene, twins, req, show_speed=args.speed)
            save_blend(prepare, folders)
            if job:
                _write_job(job, prepare, req.output)
            say(f"render each panel scene on any Blender: blender -b {shlex.quote(prepare)} -S \"QF Panel Euler\" "
                f"-s {first} -e {last} -a")
        else:
            say("composing")
            folders.make_parent(req.output)
            speeds, key_frames = clip_speeds(twins, first, last, target) if args.speed else (None, ())
            with blender_reports():
                clip.compose(req.output, list(twins), clip_labels(target), first, last, req.panel_width,
                             req.panel_height, req.fps, req.title, fps_base=req.fps_base, speeds=speeds,
                             key_frames=key_frames)
            print(req.output)
    except ValueError as exc:
        raise CliError(str(exc)) from None


def _write_job(path, prepared, output):
    """The farm job (addon/farm/comparison_job.yaml) filled in for the file just prepared."""
    from ..farm.job import write_job
    values, panels = prepared_job_values(output)
    values["PreparedBlend"] = prepared
    say(f"wrote the farm job {checked(write_job, path, values, panels)}: openjd run it, or submit it to a farm")
