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
from ..blender.compare.smoothing import smoothing_sentence
from ..blender.compare.twins import twins_of
from ..samples.flights import SAMPLES
from .bones import bones_of, capturable, compared_target, flown, named
from .errors import LINE, CliError, error_line
from .render import cmd_render
from .session import checked, flight_object, object_of, op, open_blend, output, save_blend, say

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
    bones = bones_of(obj, args.bone)
    if bones:                                        # the armature's bones, in one step
        new = [{"name": n} for n in capturable(obj, [n for n in bones if not obj.pose.bones[n].qflight.keys])]
        if new:
            op("capture_keys", obj, bones=new)
        op("bake", obj, bones=[{"name": n} for n in bones], **kw)
        for n in bones:
            _say_baked(f"'{obj.name}' bone '{n}'", obj.pose.bones[n].qflight, args.smooth)
        if save:
            save_blend(save, folders)
        return
    settings, label = flown(obj)
    if not settings.keys:
        op("capture_keys", obj)
    op("bake", obj, **kw)
    _say_baked(label, settings, args.smooth)
    if save:
        save_blend(save, folders)


def _say_baked(label, s, smooth=None):
    """The bake's result, on stdout (as compare's verdicts)."""
    smooth = s.smooth_deg if smooth is None else smooth
    if smooth > 0:
        print(f"baked {label} smoothed within {smooth:g}°: {s.last_keys} rotation keys, largest departure "
              f"from the recording {s.last_error_deg:.4f}°, jitter {s.last_jitter_before:.4f} → "
              f"{s.last_jitter_after:.4f}°/frame²", flush=True)
    else:
        print(f"baked {label}: {s.last_keys} rotation keys, max error {s.last_error_deg:.4f}°", flush=True)


def cmd_fix_flips(args, folders):
    save = output(args.save, "--save")
    open_blend(args)
    obj = object_of(args)
    bones = bones_of(obj, args.bone, "fix")
    from ..blender.animation.bone_target import BoneTarget
    from ..blender.animation.target import Target
    from ..blender.stack.flips import flipped_keys
    targets = [BoneTarget(obj, n) for n in bones] if bones else [Target(obj)]
    frames = [flipped_keys(t) for t in targets]
    op("fix_flips", obj, **({"bones": [{"name": n} for n in bones]} if bones else {}))
    for t, fixed in zip(targets, frames):
        what = f"'{obj.name}'" + (f" bone '{t.bone_name}'" if t.kind == "BONE" else "")
        many = "s" if len(fixed) != 1 else ""
        say(names.names_line(f"fixed the quaternion flips of {what}: negated the key{many} at frame{many} ",
                             [f"{f:g}" for f in fixed], limit=LINE - len("qflight: "), kind="frame") if fixed else
            f"{what} has no quaternion flips: its keys were already continuous")
    if save:
        save_blend(save, folders)


def cmd_compare(args, folders):
    save = output(args.save, "--save")
    metrics = checked(files.metrics_outputs, args.metrics, "--metrics") if args.metrics is not None else None
    open_blend(args)
    obj = object_of(args)
    bones = bones_of(obj, args.bone, "compare")
    named = {"bones": [{"name": bones[0]}]} if bones else {}
    settings = obj.pose.bones[bones[0]].qflight if bones else flown(obj)[0]
    if not settings.keys:
        op("capture_keys", obj, **named)
    op("compare", obj, euler_order=args.euler_order, euler_filter=args.euler_filter, **named)
    _print_verdicts(settings)
    if metrics:
        folders.make_parent(metrics[0])
        op("export_metrics", obj, filepath=metrics[0], **named)
    if save:
        save_blend(save, folders)


def _print_verdicts(settings):
    doc = json.loads(settings.comparison)
    for m in doc["twins"].values():
        print(m["verdict"])
    if "smoothing" in doc:
        print(smoothing_sentence(doc["smoothing"]))


def check_report_outputs(folder, clip_path=None, option="--output"):
    """Every file the report writes into ``folder``, checked before any work (no partial report)."""
    checked(files.metrics_outputs, os.path.join(folder, "metrics.json"), option)
    checked(files.check_output, os.path.join(folder, "index.html"), option)
    if clip_path and os.path.abspath(os.path.dirname(clip_path)) != os.path.abspath(folder):
        checked(files.check_output, os.path.join(folder, os.path.basename(clip_path)), option)


def write_report(obj, folder, clip_path=None, clip_frames=None, target=None, bones=None):
    """Export the metrics of ``obj``'s comparison (or ``target``'s: a bone, named by ``bones`` when
    given on the command line) into ``folder`` and write index.html there.

    ``clip_frames``: (first, last) scene frames the clip shows (default: the key range)."""
    from ..blender.output import metrics_files, report_inputs
    from ..blender.animation.target import Target
    from ..render.report_html import write_report as write_html
    target = target or Target(obj)
    if not target.settings.comparison:
        raise CliError(f"'{target.name}' has no comparison: run `compare` first")
    folder = checked(files.check_output, folder, "--output", folder=True)
    check_report_outputs(folder, clip_path)
    base = os.path.join(folder, "metrics.json")
    op("export_metrics", obj, filepath=base, **named(target, bones))
    with open(base) as f:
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
    print(write_report(obj, folder, clip_path, clip_frames=frames, target=target, bones=args.bone))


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
    op("compare", cam)
    _print_verdicts(cam.qflight)
    clip_path = os.path.join(out, "comparison.mp4")
    w, h = args.panel_size
    folders.make(out)
    op("render_comparison", cam, filepath=clip_path, panel_width=w, panel_height=h)
    folders.make(os.path.join(out, "report"))
    say("writing the report")
    report_path = write_report(cam, os.path.join(out, "report"), clip_path)
    save_blend(os.path.join(out, f"{args.sample}.blend"), folders)
    print(f"\nclip:   {clip_path}\nreport: {report_path}")


_COMMANDS = {"samples": cmd_samples, "bake": cmd_bake, "compare": cmd_compare, "render": cmd_render,
             "report": cmd_report, "demo": cmd_demo, "fix-flips": cmd_fix_flips}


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
