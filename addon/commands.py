"""The CLI's commands (``addon/cli.py`` parses; this runs them, with bpy).

Order of every command: check each output (:func:`addon.files.check_output`) and
input, then open the file and do the work, then write the outputs atomically. A
refusal or failure is one line on stderr and exit status 1; the folders the command
created for its outputs are removed again when it fails.
"""

import json
import os
import sys

import bpy

import addon
from addon import files, options
from addon.blender import compare as compare_lib
from addon.samples.flights import FLIGHTS

__all__ = ["run", "write_report", "CliError", "save_blend", "check_blend"]

_BLEND_MAGIC = (b"BLENDER", b"\x1f\x8b", b"\x28\xb5\x2f\xfd")     # plain, gzip, zstd


class CliError(Exception):
    pass


def say(msg):
    print(f"qflight: {msg}", file=sys.stderr, flush=True)


def _checked(fn, *a, **kw):
    try:
        return fn(*a, **kw)
    except ValueError as exc:
        raise CliError(str(exc)) from None


def _op(name, obj, **kw):
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj]):
        try:
            return getattr(bpy.ops.qflight, name)("EXEC_DEFAULT", **kw)
        except RuntimeError as exc:                  # an operator's ERROR report
            lines = str(exc).strip().splitlines() or [type(exc).__name__]
            if "Traceback" in lines[0]:              # the operator itself failed: its last line says why
                raise CliError(f"qflight.{name} failed: {lines[-1].strip()}") from None
            raise CliError(lines[0].removeprefix("Error: ")) from None


def check_blend(path, option="--blend"):
    """An existing, readable .blend file (by its first bytes, not its name); returns it absolute."""
    path = _checked(files.check_input, path, option)
    with open(path, "rb") as f:
        head = f.read(7)
    if not head.startswith(_BLEND_MAGIC):
        raise CliError(f"{option} {path}: is not a .blend file")
    return path


def _open(args):
    if getattr(args, "blend", None):
        path = check_blend(args.blend)
        try:
            bpy.ops.wm.open_mainfile(filepath=path)
        except RuntimeError as exc:
            why = str(exc).strip().splitlines()[0].removeprefix("Error: ")
            raise CliError(f"--blend {path}: cannot be opened by Blender {bpy.app.version_string}: {why}") from None


def _object(args):
    name = getattr(args, "object", None)
    if name is not None:
        obj = bpy.data.objects.get(name)
        if obj is None:
            raise CliError(f"--object {name!r}: no such object (objects: {', '.join(o.name for o in bpy.data.objects)})")
        return obj
    sc = bpy.context.scene
    for cand in (sc.camera, bpy.context.view_layer.objects.active):
        if cand is not None and not cand.get("qflight_twin"):
            return cand
    raise CliError("no object given and the scene has no camera: pass --object NAME")


def save_blend(path, folders=None):
    """Save the open file as ``path`` (checked), atomically; the open file keeps its own path."""
    path = _checked(files.check_output, path, "the .blend", (".blend",))
    if folders is not None:
        folders.make_parent(path)
    with files.atomic_path(path) as tmp:
        bpy.ops.wm.save_as_mainfile(filepath=tmp, copy=True, check_existing=False)
    say(f"saved {path}")


def _out(path, option, suffixes=(".blend",), folder=False):
    return _checked(files.check_output, path, option, suffixes, folder) if path else None


def cmd_samples(args, folders):
    if args.action == "list":
        for name, fn in FLIGHTS.items():
            print(f"{name:12s} {fn().description}")
        return
    from addon.samples.scenes import build_sample
    out = _out(args.output, "--output")
    bpy.ops.wm.read_homefile(use_empty=True)
    scene, cam = build_sample(args.name, bpy.context.scene)
    scene.name = args.name
    say(f"built sample {args.name}: camera '{cam.name}' with {len(cam.qflight.keys)} key poses")
    if out:
        save_blend(out, folders)


def _flight_object(args):
    """Open ``--blend``, pick the object, capture its key poses if it has none yet."""
    _open(args)
    obj = _object(args)
    if not obj.qflight.keys:
        _op("capture_keys", obj)
    return obj


def cmd_bake(args, folders):
    save = _out(args.save, "--save")
    obj = _flight_object(args)
    kw = {k: v for k, v in dict(method=args.method, timing=args.timing, tolerance_deg=args.tolerance,
                                subframes=args.subframes).items() if v is not None}
    _op("bake", obj, **kw)
    say(f"baked '{obj.name}': {obj.qflight.last_keys} rotation keys, max error {obj.qflight.last_error_deg:.4f}°")
    if save:
        save_blend(save, folders)


def cmd_compare(args, folders):
    save = _out(args.save, "--save")
    metrics = _checked(files.metrics_outputs, args.metrics, "--metrics") if args.metrics else None
    obj = _flight_object(args)
    _op("compare", obj, euler_order=args.euler_order, euler_filter=args.euler_filter)
    _print_verdicts(obj)
    if metrics:
        folders.make_parent(metrics[0])
        _op("export_metrics", obj, filepath=metrics[0])
    if save:
        save_blend(save, folders)


def _render_request(args, obj, twins):
    from addon.blender.operators.render import clip_request
    frames = args.frames
    if frames is None:
        keys = sorted(p.frame for p in obj.qflight.keys)
        if not keys:
            raise CliError(f"'{obj.name}' has no key poses: pass --frames A..B")
        frames = options.check_frame_range(int(keys[0]), int(keys[-1]))
    w, h = args.panel_size
    sc = bpy.context.scene
    return clip_request(args.output, frames[0], frames[-1], args.engine, w, h, args.fps,
                        f"{sc.name}: {obj.name}", None, False, sc)


def cmd_render(args, folders):
    from addon.render import clip
    out = _out(args.output, "--output", (".mp4",))
    prepare = _out(args.prepare, "--prepare")
    job = _out(getattr(args, "job", None), "--job", (".yaml", ".yml"))
    _open(args)
    obj = _object(args)
    twins = compare_lib.twins_of(obj.name)
    if not twins:
        raise CliError(f"'{obj.name}' has no comparison twins: run `compare` first")
    if not (args.panel or args.compose or args.prepare):
        w, h = args.panel_size
        kw = {"filepath": out, "engine": args.engine, "panel_width": w, "panel_height": h,
              "keep_panels": args.keep_panels, "show_speed": args.speed}
        if args.fps is not None:
            kw["fps"] = args.fps
        if args.frames is not None:
            kw.update(frame_start=args.frames[0], frame_end=args.frames[1])
        if args.panels:
            kw["panels"] = args.panels
        folders.make_parent(out)
        _op("render_comparison", obj, **kw)
        print(out)
        return
    req = _checked(_render_request, args, obj, twins)
    _checked(req.validate, twins)
    _checked(files.check_output, req.panel_root, "the panel folder of --output", folder=True)  # the farm's frames
    first, last = req.frame_start, req.frame_end
    from addon.blender.operators.render import clip_labels
    try:
        if args.panel:
            kind = args.panel.upper()
            if kind not in twins:
                raise CliError(f"--panel {args.panel}: no such twin; accepted: {', '.join(k.lower() for k in twins)}")
            scenes = clip.prepare_panels(bpy.context.scene, {kind: twins[kind]}, req)
            say(f"rendering panel {args.panel} frames {first}..{last}")
            folders.make(clip.panel_dir(req.output, kind))
            clip.render_chunk(scenes[kind], first, last)
            clip.remove_panels()
        elif args.prepare:
            clip.prepare_panels(bpy.context.scene, twins, req)
            save_blend(prepare, folders)
            if job:
                _write_job(job, prepare, req.output)
            say("render each panel scene on any Blender: blender -b FILE -S \"QF Panel Euler\" -s A -e B -a")
        else:
            say("composing")
            folders.make_parent(req.output)
            clip.compose(req.output, list(twins), clip_labels(obj), first, last, req.panel_width,
                         req.panel_height, req.fps, req.title, fps_base=req.fps_base)
            print(req.output)
    except ValueError as exc:
        raise CliError(str(exc)) from None


def _write_job(path, prepared, output):
    """The farm job (addon/farm/comparison_job.yaml) filled in for the file just prepared."""
    from addon.blender.farm import prepared_job_values
    from addon.farm.job import write_job
    values, panels = prepared_job_values(output)
    values["PreparedBlend"] = prepared
    say(f"wrote the farm job {_checked(write_job, path, values, panels)}: openjd run it, or submit it to a farm")


def _print_verdicts(obj):
    for m in json.loads(obj.qflight.comparison)["twins"].values():
        print(m["verdict"])


def write_report(obj, folder, clip_path=None, clip_frames=None):
    """Export the metrics of ``obj``'s comparison into ``folder`` and write index.html there.

    ``clip_frames``: (first, last) scene frames the clip shows (default: the key range)."""
    from addon.blender import report
    from addon.render.report_html import write_report as write_html
    if not obj.qflight.comparison:
        raise CliError(f"'{obj.name}' has no comparison: run `compare` first")
    folder = _checked(files.check_output, folder, "--output", folder=True)
    base = os.path.join(folder, "metrics.json")
    _op("export_metrics", obj, filepath=base)
    with open(base) as f:
        doc = json.load(f)
    plots = [os.path.join(folder, f"metrics_{n}.png") for n in report.PLOTS]
    extras = report.report_inputs(obj, compare_lib.twins_of(obj.name), *(clip_frames or ()))
    return write_html(folder, doc, clip_path, plots, title=f"Quaternion Flight: {bpy.context.scene.name}", **extras)


def cmd_report(args, folders):
    folder = _out(args.output, "--output", folder=True)
    clip_path = _checked(files.check_input, args.clip, "--clip") if args.clip else None
    if clip_path and not clip_path.lower().endswith(".mp4"):
        raise CliError(f"--clip {clip_path}: must be the comparison clip, an .mp4")
    _open(args)
    obj = _object(args)
    if not obj.qflight.comparison:
        raise CliError(f"'{obj.name}' has no comparison: run `compare` first")
    folders.make(folder)
    print(write_report(obj, folder, clip_path))


def cmd_demo(args, folders):
    from addon.samples.scenes import build_sample
    out = _out(args.out or os.path.join("out", args.sample), "--out", folder=True)
    for name in ("comparison.mp4", os.path.join("report", "index.html"), f"{args.sample}.blend"):
        _out(os.path.join(out, name), "--out", ())
    bpy.ops.wm.read_homefile(use_empty=True)
    scene, cam = build_sample(args.sample, bpy.context.scene)
    scene.name = args.sample
    say(f"built sample {args.sample}")
    _op("compare", cam)
    _print_verdicts(cam)
    clip_path = os.path.join(out, "comparison.mp4")
    w, h = args.panel_size
    folders.make(out)
    _op("render_comparison", cam, filepath=clip_path, panel_width=w, panel_height=h)
    folders.make(os.path.join(out, "report"))
    report_path = write_report(cam, os.path.join(out, "report"), clip_path)
    save_blend(os.path.join(out, f"{args.sample}.blend"), folders)
    print(f"\nclip:   {clip_path}\nreport: {report_path}")


_COMMANDS = {"samples": cmd_samples, "bake": cmd_bake, "compare": cmd_compare, "render": cmd_render,
             "report": cmd_report, "demo": cmd_demo}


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
    print(f"qflight {args.command}: error: {msg}", file=sys.stderr)
    return 1
