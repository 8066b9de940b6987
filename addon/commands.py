"""The CLI's commands (``addon/cli.py`` parses; this runs them, with bpy).

Order of every command: check each output (:func:`addon.files.check_output`) and
input, then open the file and do the work, then write the outputs atomically. A
refusal or failure is one line on stderr and exit status 1; the folders the command
created for its outputs are removed again when it fails.
"""

import json
import os
import sys

import re

import bpy

import addon
from addon import files
from addon.blender import compare as compare_lib
from addon.console import blender_reports
from addon.samples.flights import FLIGHTS

__all__ = ["run", "write_report", "CliError", "save_blend", "check_blend", "say", "op", "open_blend",
           "flight_object", "output", "checked", "object_of"]

_BLEND_MAGIC = (b"BLENDER", b"\x1f\x8b", b"\x28\xb5\x2f\xfd")     # plain, gzip, zstd
# The file's Blender version in its header: "BLENDER-v405" (up to 4.x) or "BLENDER17-01v0500" (5.0 on).
# Compressed files often keep the header's bytes as a literal near the start.
_BLEND_VERSION = re.compile(rb"BLENDER(?:[_-][vV](\d)(\d\d)|\d\d-\d\d[vV](\d\d)(\d\d))")


class CliError(Exception):
    pass


def say(msg):
    print(f"qflight: {msg}", file=sys.stderr, flush=True)


def checked(fn, *a, **kw):
    try:
        return fn(*a, **kw)
    except ValueError as exc:
        raise CliError(str(exc)) from None


def op(name, obj, **kw):
    """Run ``qflight.<name>`` on ``obj`` headless; its ERROR report becomes a ``CliError``.
    Blender's echo of the reports is sorted (addon.console): warnings on stderr, no Info echoes."""
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj]), blender_reports():
        try:
            return getattr(bpy.ops.qflight, name)("EXEC_DEFAULT", **kw)
        except RuntimeError as exc:                  # an operator's ERROR report
            lines = str(exc).strip().splitlines() or [type(exc).__name__]
            if "Traceback" in lines[0]:              # the operator itself failed: its last line says why
                raise CliError(f"qflight.{name} failed: {lines[-1].strip()}") from None
            raise CliError(lines[0].removeprefix("Error: ")) from None


def check_blend(path, option="--blend"):
    """An existing, readable .blend file (by its first bytes, not its name); returns it absolute."""
    path = checked(files.check_input, path, option)
    with open(path, "rb") as f:
        head = f.read(64)
    if not head:
        raise CliError(f"{option} {path}: is empty (0 bytes), not a .blend file")
    if not head.startswith(_BLEND_MAGIC):
        raise CliError(f"{option} {path}: is not a .blend file")
    m = _BLEND_VERSION.search(head)
    if m:
        major, minor = (int(g) for g in (m.group(1, 2) if m.group(1) else m.group(3, 4)))
        _refuse_newer(path, (major, minor), option)
    return path


def _refuse_newer(path, version, option):
    if tuple(version) > tuple(bpy.app.version[:2]):
        raise CliError(f"{option} {path}: was saved by Blender {version[0]}.{version[1]}, newer than this "
                       f"Blender {bpy.app.version_string}: open it with Blender {version[0]}.{version[1]} or later")


def open_blend(args):
    """Open ``--blend`` if given: checked first, Blender's own failure as one line, a newer file refused."""
    if getattr(args, "blend", None) is not None:
        path = check_blend(args.blend)
        try:
            with blender_reports():
                bpy.ops.wm.open_mainfile(filepath=path)
        except RuntimeError as exc:
            why = str(exc).strip().splitlines()[0].removeprefix("Error: ")
            raise CliError(f"--blend {path}: cannot be opened by Blender {bpy.app.version_string}: {why}") from None
        _refuse_newer(path, bpy.data.version[:2], "--blend")


def object_of(args):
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
    path = checked(files.check_output, path, "the .blend", (".blend",))
    if folders is not None:
        folders.make_parent(path)
    # Blender's "Saved copy as <temporary name>" echo is dropped: the user reads the final name.
    with files.atomic_path(path) as tmp, blender_reports():
        bpy.ops.wm.save_as_mainfile(filepath=tmp, copy=True, check_existing=False)
    say(f"saved {path}")


def output(path, option, suffixes=(".blend",), folder=False):
    """``path`` checked as the output ``option`` (None when the option was not given)."""
    return checked(files.check_output, path, option, suffixes, folder) if path is not None else None


def cmd_samples(args, folders):
    if args.action == "list":
        for name, fn in FLIGHTS.items():
            print(f"{name:12s} {fn().description}")
        return
    from addon.samples.scenes import build_sample
    out = output(args.output, "--output")
    bpy.ops.wm.read_homefile(use_empty=True)
    scene, cam = build_sample(args.name, bpy.context.scene)
    scene.name = args.name
    say(f"built sample {args.name}: camera '{cam.name}' with {len(cam.qflight.keys)} key poses")
    if out:
        save_blend(out, folders)


def flight_object(args):
    """Open ``--blend``, pick the object, capture its key poses if it has none yet."""
    open_blend(args)
    obj = object_of(args)
    if not obj.qflight.keys:
        op("capture_keys", obj)
    return obj


def cmd_bake(args, folders):
    save = output(args.save, "--save")
    obj = flight_object(args)
    kw = {k: v for k, v in dict(method=args.method, timing=args.timing, tolerance_deg=args.tolerance,
                                subframes=args.subframes).items() if v is not None}
    op("bake", obj, **kw)
    say(f"baked '{obj.name}': {obj.qflight.last_keys} rotation keys, max error {obj.qflight.last_error_deg:.4f}°")
    if save:
        save_blend(save, folders)


def cmd_compare(args, folders):
    save = output(args.save, "--save")
    metrics = checked(files.metrics_outputs, args.metrics, "--metrics") if args.metrics is not None else None
    obj = flight_object(args)
    op("compare", obj, euler_order=args.euler_order, euler_filter=args.euler_filter)
    _print_verdicts(obj)
    if metrics:
        folders.make_parent(metrics[0])
        op("export_metrics", obj, filepath=metrics[0])
    if save:
        save_blend(save, folders)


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
    folder = checked(files.check_output, folder, "--output", folder=True)
    base = os.path.join(folder, "metrics.json")
    op("export_metrics", obj, filepath=base)
    with open(base) as f:
        doc = json.load(f)
    plots = [os.path.join(folder, f"metrics_{n}.png") for n in report.PLOTS]
    extras = report.report_inputs(obj, compare_lib.twins_of(obj.name), *(clip_frames or ()))
    return write_html(folder, doc, clip_path, plots, title=f"Quaternion Flight: {bpy.context.scene.name}", **extras)


def cmd_report(args, folders):
    folder = output(args.output, "--output", folder=True)
    clip_path = checked(files.check_input, args.clip, "--clip") if args.clip is not None else None
    if clip_path and not clip_path.lower().endswith(".mp4"):
        raise CliError(f"--clip {clip_path}: must be the comparison clip, an .mp4")
    open_blend(args)
    obj = object_of(args)
    if not obj.qflight.comparison:
        raise CliError(f"'{obj.name}' has no comparison: run `compare` first")
    folders.make(folder)
    print(write_report(obj, folder, clip_path))


def cmd_demo(args, folders):
    from addon.samples.scenes import build_sample
    out = output(args.out or os.path.join("out", args.sample), "--out", folder=True)
    for name in ("comparison.mp4", os.path.join("report", "index.html"), f"{args.sample}.blend"):
        output(os.path.join(out, name), "--out", ())
    bpy.ops.wm.read_homefile(use_empty=True)
    scene, cam = build_sample(args.sample, bpy.context.scene)
    scene.name = args.sample
    say(f"built sample {args.sample}")
    op("compare", cam)
    _print_verdicts(cam)
    clip_path = os.path.join(out, "comparison.mp4")
    w, h = args.panel_size
    folders.make(out)
    op("render_comparison", cam, filepath=clip_path, panel_width=w, panel_height=h)
    folders.make(os.path.join(out, "report"))
    report_path = write_report(cam, os.path.join(out, "report"), clip_path)
    save_blend(os.path.join(out, f"{args.sample}.blend"), folders)
    print(f"\nclip:   {clip_path}\nreport: {report_path}")


def cmd_render(args, folders):
    from addon.commands_render import cmd_render as render
    return render(args, folders)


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
