"""The CLI's commands (:mod:`addon.cli` parses; this runs them, with bpy).

Order of every command: check each output (:func:`addon.files.check_output`) and
input, then open the file and do the work, then write the outputs atomically. A
refusal or failure is one line on stderr and exit status 1; the folders the command
created for its outputs are removed again when it fails.
"""

import json
import math
import os
import sys

import bpy

import addon
from .. import console, files, names, progress
from ..blender.compare.twins import twins_of
from ..blender.operations import bake as bake_op, capture as capture_op, compare as compare_op, \
    flips as flips_op, metrics as metrics_op, render as render_op
from ..samples.flights import SAMPLES
from .bones import capturable, compared_target, every_animated_bone, label, targets_of
from .errors import LINE, CliError, error_line
from .gltf import COMMANDS as GLTF_COMMANDS
from .render import cmd_render
from .session import checked, object_of, open_blend, operation, output, save_blend, say

__all__ = ["run", "write_report"]


def cmd_samples(args, folders):
    if args.action == "list":
        for name, fn in SAMPLES.items():
            print(f"{name:15s} {fn().description}")
        return
    from ..samples.rigs import sample_key_count
    from ..samples.scenes import build_sample
    out = output(args.output, "--output")
    bpy.ops.wm.read_homefile(use_empty=True)
    scene, cam = build_sample(args.name, bpy.context.scene)
    scene.name = args.name
    say(f"built sample {args.name}: {cam.type.lower()} '{cam.name}' with {sample_key_count(cam)} key poses")
    if out:
        save_blend(out, folders)


def cmd_bake(args, folders):
    save = output(args.save, "--save")
    kw = {k: v for k, v in dict(method=args.method, timing=args.timing, tolerance_deg=args.tolerance,
                                subframes=args.subframes, smooth_deg=args.smooth).items() if v is not None}
    open_blend(args)
    obj = object_of(args)
    targets = every_animated_bone(obj) if args.all_bones else targets_of(obj, args.bone)   # in one step
    fresh = [t for t in targets if not t.settings.keys]
    if args.bone:
        capturable(obj, fresh)
    if fresh:
        if len(fresh) > 1:
            say(f"capturing the key poses of {len(fresh)} bones of '{obj.name}'")
        operation(capture_op.op, fresh)
    baked = operation(bake_op.op, targets, overrides=kw)
    for target, request, result in zip(baked.targets, baked.requests, baked.results):
        _say_baked(label(obj, target), request, result)
    if save:
        save_blend(save, folders)


def _say_baked(label, request, result):
    """The bake's result, on stdout (as compare's verdicts)."""
    smoothing = result.smoothing
    if request.smooth_deg > 0:
        before, after = (smoothing.jitter_before, smoothing.jitter_after) if smoothing else (0.0, 0.0)
        print(f"baked {label} smoothed within {request.smooth_deg:g}°: {result.rotation_keys} rotation keys, "
              f"largest departure from the recording {result.max_error_deg:.4f}°, jitter {before:.4f} → "
              f"{after:.4f}°/frame²", flush=True)
    else:
        print(f"baked {label}: {result.rotation_keys} rotation keys, max error {result.max_error_deg:.4f}°", flush=True)


def cmd_fix_flips(args, folders):
    save = output(args.save, "--save")
    open_blend(args)
    obj = object_of(args)
    fixed = operation(flips_op.op, targets_of(obj, args.bone, "fix"))
    for t, frames in zip(fixed.targets, fixed.frames):
        what = f"'{t.id.name}'" + (f" bone '{t.bone_name}'" if t.kind == "BONE" else "")
        many = "s" if len(frames) != 1 else ""
        say(names.names_line(f"fixed the quaternion flips of {what}: negated the key{many} at frame{many} ",
                             [f"{f:g}" for f in frames], limit=LINE - len("qflight: "), kind="frame") if frames else
            f"{what} has no quaternion flips: its keys were already continuous")
    if save:
        save_blend(save, folders)


def cmd_compare(args, folders):
    save = output(args.save, "--save")
    metrics = checked(files.metrics_outputs, args.metrics, "--metrics") if args.metrics is not None else None
    open_blend(args)
    obj = object_of(args)
    target = compared_target(obj, args.bone, "compare")
    if not target.settings.keys:
        operation(capture_op.op, [target])
    compared = operation(compare_op.op, [target],
                         overrides=dict(euler_order=args.euler_order, euler_filter=args.euler_filter))
    _print_verdicts(compared.document)
    if metrics:
        folders.make_parent(metrics[0])
        operation(metrics_op.op, [target], metrics_op.MetricsOptions(metrics[0]))
    if save:
        save_blend(save, folders)


def _print_verdicts(document):
    for line in compare_op.verdicts(document):
        print(line)


def check_report_outputs(folder, clip_path=None, option="--output"):
    """Every file the report writes into ``folder``, checked before any work (no partial report)."""
    checked(files.metrics_outputs, os.path.join(folder, "metrics.json"), option)
    checked(files.check_output, os.path.join(folder, "index.html"), option)
    if clip_path and os.path.abspath(os.path.dirname(clip_path)) != os.path.abspath(folder):
        checked(files.check_output, os.path.join(folder, os.path.basename(clip_path)), option)


def write_report(obj, folder, clip_path=None, clip_frames=None, target=None):
    """Export the metrics of ``obj``'s comparison (or ``target``'s: a bone) into ``folder`` and write
    index.html there.

    ``clip_frames``: (first, last) scene frames the clip shows (default: the key range)."""
    from ..blender.output import metrics_files, report_inputs
    from ..render.report_html import write_report as write_html
    target = target or compared_target(obj, None, "report")
    if not target.settings.comparison:
        raise CliError(f"'{target.name}' has no comparison: run `compare` first")
    folder = checked(files.check_output, folder, "--output", folder=True)
    check_report_outputs(folder, clip_path)
    base = os.path.join(folder, "metrics.json")
    operation(metrics_op.op, [target], metrics_op.MetricsOptions(base))
    with open(base) as f:                             # the report shows what the file says
        doc = json.load(f)
    plots = [os.path.join(folder, f"metrics_{n}.png") for n in metrics_files.PLOTS]
    extras = report_inputs.report_inputs(target, twins_of(target.name), *(clip_frames or ()))
    return write_html(folder, doc, clip_path, plots, title=f"Quaternion Flight: {bpy.context.scene.name}", **extras)


def cmd_report(args, folders):
    folder = output(args.output, "--output", folder=True)
    clip_path = checked(files.check_input, args.clip, "--clip") if args.clip is not None else None
    if clip_path and not clip_path.lower().endswith(".mp4"):
        raise CliError(f"--clip {clip_path}: must be the comparison clip, an .mp4")
    if clip_path:
        with open(clip_path, "rb") as f:
            head = f.read(12)
        if head[4:8] != b"ftyp":                   # every MP4 starts with its ftyp box
            raise CliError(f"--clip {clip_path}: is {'empty' if not head else 'not an MP4 video'}; "
                           "give the comparison clip that render wrote")
    check_report_outputs(folder, clip_path)
    open_blend(args)
    obj = object_of(args)
    target = compared_target(obj, args.bone, "report")
    if not target.settings.comparison:
        raise CliError(f"'{target.name}' has no comparison: run `compare` first")
    frames = args.frames
    if clip_path:
        frames = _clip_frames(clip_path, frames, target)
    elif frames is not None:
        raise CliError("--frames says which frames --clip shows: give --clip FILE.mp4 with it")
    folders.make(folder)
    print(write_report(obj, folder, clip_path, clip_frames=frames, target=target))


def _clip_frames(clip_path, frames, target):
    """The scene frames ``clip_path`` shows (``--frames``, else the key range), refused where the
    clip's length says otherwise (the report's cursor would run out of step with the video)."""
    keys = sorted(p.frame for p in target.settings.keys)
    if frames is None and not keys:
        return None
    first, last = frames if frames is not None else (int(math.floor(keys[0])), int(math.ceil(keys[-1])))
    try:
        clip = bpy.data.movieclips.load(clip_path)
    except RuntimeError:
        raise CliError(f"--clip {names.shorten_path(clip_path, 60)}: Blender cannot read it as a video; "
                       "give the comparison clip that render wrote") from None
    try:
        count = clip.frame_duration
    finally:
        bpy.data.movieclips.remove(clip)
    if count != last - first + 1:
        given = "--frames" if frames is not None else "the key range"
        raise CliError(f"--clip {names.shorten_path(clip_path, 60)}: has {count} frames, {given} {first}..{last} "
                       f"has {last - first + 1}: give the frames it was rendered with, --frames A..B")
    return first, last


def cmd_demo(args, folders):
    from ..samples.scenes import build_sample
    out = output(args.out or os.path.join("out", args.sample), "--out", folder=True)
    for name in ("comparison.mp4", f"{args.sample}.blend"):
        output(os.path.join(out, name), "--out", ())
    check_report_outputs(os.path.join(out, "report"), os.path.join(out, "comparison.mp4"), "--out")
    bpy.ops.wm.read_homefile(use_empty=True)
    scene, cam = build_sample(args.sample, bpy.context.scene)
    scene.name = args.sample
    say(f"built sample {args.sample}; comparing: four twins, measured on Blender's evaluation")
    target = compared_target(cam, None, "compare")
    _print_verdicts(operation(compare_op.op, [target]).document)
    clip_path = os.path.join(out, "comparison.mp4")
    w, h = args.panel_size
    folders.make(out)
    operation(render_op.op, [target], render_op.ClipOptions(clip_path, panel_width=w, panel_height=h))
    folders.make(os.path.join(out, "report"))
    say("writing the report")
    report_path = write_report(cam, os.path.join(out, "report"), clip_path, target=target)
    save_blend(os.path.join(out, f"{args.sample}.blend"), folders)
    print(f"\nclip:   {clip_path}\nreport: {report_path}")


_COMMANDS = {"samples": cmd_samples, "bake": cmd_bake, "compare": cmd_compare, "render": cmd_render,
             "report": cmd_report, "demo": cmd_demo, "fix-flips": cmd_fix_flips, **GLTF_COMMANDS}


def run(args):
    """Run the parsed command; returns the exit status (0, or 1 after a one-line error)."""
    addon.register()
    try:
        with files.Folders() as folders:
            _COMMANDS[args.command](args, folders)
        return 0
    except CliError as exc:
        msg = str(exc)
    except (ValueError, RuntimeError) as exc:           # a library refusal or a Blender failure
        msg = str(exc).strip().splitlines()[0].removeprefix("Error: ") if str(exc).strip() else type(exc).__name__
    except OSError as exc:
        msg = f"{exc.strerror or exc}: {exc.filename}" if exc.filename else str(exc)
    except KeyboardInterrupt:                           # Ctrl-C: temporaries and new folders are gone
        print(f"qflight {args.command}: cancelled; no output was replaced", file=sys.stderr)
        return 130
    finally:
        addon.unregister()
    progress.clear_line()
    for line in console.failure_lines(error_line(args.command, msg)):
        print(line, file=sys.stderr)
    return 1
